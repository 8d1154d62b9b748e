#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The rooms of the source tree and what each may include (ctest: Docs.IncludesFollowTheRooms;
docs/architecture.md).

1. Each library folder includes only the folders below it (dependencies point down).
2. In model/, the physics (every file but the I/O and report files named in IO) includes neither
   yaml-cpp nor nlohmann-json nor an I/O file: the simulator reads no file format. The few
   places that still do are listed in KNOWN, each with where it goes; a new one fails.

Prints every include that breaks a rule, with its file and line, and exits 1 if there is one.

    scripts/check_includes.py [REPO]
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))

# Who may include whom (a folder always includes itself).
BELOW = {
    "model": set(),
    "distributed": set(),
    "datasets": {"model"},
    "estimation": {"model"},
    "verification": {"model"},
    "fitting": {"model", "datasets", "distributed"},
    "sensitivity": {"model", "distributed"},
    "python": {"model", "datasets", "estimation", "verification", "fitting", "sensitivity", "distributed"},
    "apps": {"model", "datasets", "estimation", "verification", "fitting", "sensitivity", "distributed"},
}
# model/'s input, output and report files (the io/ and reports/ rooms to be).
IO = {"input", "vehicle_io", "atomic_file", "provenance", "table_schema", "process", "plot", "thesis", "version",
      "errors"}
FORMATS = re.compile(r'#include\s*<(yaml-cpp|nlohmann)/')
SUBSIM = re.compile(r'#include\s*"([a-z_]+)/([a-z_0-9]+)\.h"')
# Physics files that still touch I/O, and why: each is to move, not to grow.
KNOWN = {
    ("model/maneuver.cc", "model/provenance.h"): "the maneuver loader lives beside Maneuver::breakpoints",
    ("model/maneuver.cc", "model/vehicle_io.h"): "the maneuver loader reads the vehicle's option keys",
    ("model/simulator.cc", "model/atomic_file.h"): "write_csv, the trajectory writer",
}

bad = []
checked = 0
for room in BELOW:
    top = os.path.join(root, room)
    for d, _, files in os.walk(top):
        for name in files:
            if not name.endswith((".cc", ".h")):
                continue
            path = os.path.join(d, name)
            rel = os.path.relpath(path, root)
            stem = os.path.splitext(name)[0]
            physics = room == "model" and stem not in IO
            with open(path, encoding="utf-8") as f:
                for no, line in enumerate(f, 1):
                    m = SUBSIM.search(line)
                    if m:
                        checked += 1
                        folder, header = m.group(1), m.group(2)
                        if folder in BELOW and folder != room and folder not in BELOW[room]:
                            bad.append("%s:%d: %s/ includes %s/%s.h, a room above it" % (rel, no, room, folder, header))
                        if physics and folder == "model" and header in IO and header != "errors":
                            if (rel, "model/%s.h" % header) not in KNOWN:
                                bad.append("%s:%d: the physics includes model/%s.h, an I/O file" % (rel, no, header))
                    if physics and FORMATS.search(line):
                        checked += 1
                        bad.append("%s:%d: the physics includes a file format library (%s)" % (rel, no, line.strip()))

for b in bad:
    print(b)
print("includes: %d checked, %d break the rooms' rules" % (checked, len(bad)))
sys.exit(1 if bad else 0)
