# SPDX-License-Identifier: BSD-3-Clause
"""Long calls release the GIL (another thread runs meanwhile) and end in KeyboardInterrupt on
Ctrl-C, promptly, in a sweep on two workers and in a fit."""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import subsim


def test_a_long_call_releases_the_gil():
    v = subsim.load_vehicle("nps_auv2")
    done = {}

    def work():
        t0 = time.monotonic()
        subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU"], samples=256,
                           duration=60, threads=1)
        done["seconds"] = time.monotonic() - t0

    th = threading.Thread(target=work)
    ticks = 0
    th.start()
    while th.is_alive():
        ticks += 1
        time.sleep(0.001)
    th.join()
    assert done["seconds"] > 0.3  # long enough to tell
    # With the GIL held the main thread could not run until the call returned (a tick or two);
    # released, it ticks about once a millisecond.
    assert ticks >= 0.1 * done["seconds"] / 0.001, (ticks, done)


def interrupted(body):
    """Runs body in a fresh interpreter, sends SIGINT after 2 s, returns (rc, seconds, stderr)."""
    code = textwrap.dedent("""
        import sys, time, subsim
        v = subsim.load_vehicle("nps_auv2")
        print("started", flush=True)
        try:
            %s
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True)
            sys.exit(7)
        print("finished", flush=True)
    """) % body
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    return p.returncode, time.monotonic() - t0, out, err


def test_ctrl_c_stops_a_sweep_on_two_workers():
    rc, seconds, out, err = interrupted(
        'subsim.sensitivity(v, "turning_circle", method="sobol", params=["NDR", "NRU", "YVU"], '
        'samples=200000, threads=2)')
    assert rc == 7 and "KeyboardInterrupt" in out, (rc, out, err)
    assert seconds < 5, seconds


def test_ctrl_c_stops_a_fit():
    trials = ", ".join('("%s", "%s/trials/nps_auv2_%s.csv")' % (m, subsim.datasets_dir(), m)
                       for m in ("turning_circle", "zigzag20", "depth_change"))
    rc, seconds, out, err = interrupted(
        'subsim.fit(v, [%s], free=["YVU", "YRU", "NVU", "NRU", "ZWU", "ZQU", "MWU", "MQU"], '
        'sensors="ins_dvl_depth", multistart=500)' % trials)
    assert rc == 7 and "KeyboardInterrupt" in out, (rc, out, err)
    assert seconds < 5, seconds
