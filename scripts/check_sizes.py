#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Sizes of the sources outside tests/ (ctest: Docs.SizesWithinLimits; docs/architecture.md):
no file over 600 lines and no function over 120 lines, function lengths as pmccabe (Debian's
package of that name) counts them. A file or function over them fails, unless KNOWN lists it
(with its length and where it is to go; none does today, and a listed one may not grow). Prints
the largest files and functions either way.

    scripts/check_sizes.py [REPO]
"""
import os
import re
import shutil
import subprocess
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
FILE_LIMIT, FUNCTION_LIMIT = 600, 120
# Larger than the limits, with their length and where each goes (to be split; none may grow).
KNOWN = {}


def sources():
    out = subprocess.run(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard", "*.cc", "*.h", "*.py", "*.sh"], check=True,
                         capture_output=True, text=True).stdout.split()
    return [f for f in out if not f.startswith("tests/")]


def main():
    if not shutil.which("pmccabe"):
        print("check_sizes: pmccabe not found (scripts/install_deps.sh format)")
        return 1
    files = sources()
    bad, seen = [], set()
    lengths = []
    for f in files:
        with open(os.path.join(root, f), encoding="utf-8") as fh:
            n = sum(1 for _ in fh)
        lengths.append((n, f))
        if n > FILE_LIMIT:
            seen.add(f)
            known = KNOWN.get(f)
            if not known or n > known[0]:
                bad.append("%s: %d lines (limit %d%s)" % (f, n, FILE_LIMIT, ", was %d" % known[0] if known else ""))
    cxx = [os.path.join(root, f) for f in files if f.endswith((".cc", ".h"))]
    out = subprocess.run(["pmccabe"] + cxx, capture_output=True, text=True).stdout
    functions = []
    for line in out.splitlines():
        m = re.match(r"\d+\t\d+\t\d+\t\d+\t(\d+)\t(.+)\((\d+)\): (.+)$", line)
        if not m:
            continue
        n, path, at, name = int(m.group(1)), os.path.relpath(m.group(2), root), m.group(3), m.group(4)
        functions.append((n, "%s (%s:%s)" % (name, path, at)))
        if n > FUNCTION_LIMIT:
            seen.add(name)
            known = KNOWN.get(name)
            if not known or n > known[0]:
                bad.append("%s (%s:%s): %d lines (limit %d%s)" %
                           (name, path, at, n, FUNCTION_LIMIT, ", was %d" % known[0] if known else ""))
    print("largest files:", ", ".join("%s %d" % (f, n) for n, f in sorted(lengths, reverse=True)[:6]))
    print("largest functions:", ", ".join("%s %d" % (f, n) for n, f in sorted(functions, reverse=True)[:6]))
    for name in sorted(set(KNOWN) - seen):
        print("now within the limits, take it out of KNOWN: %s" % name)
    for b in bad:
        print(b)
    print("sizes: %d files, %d functions; %d over the limits and not listed (or grown)" %
          (len(files), len(functions), len(bad)))
    return 1 if bad else 0


sys.exit(main())
