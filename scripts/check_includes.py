#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The rooms of the source tree and what each may include (ctest: Docs.IncludesFollowTheRooms;
docs/architecture.md).

1. Each library folder includes only the folders below it (dependencies point down).
2. model/, the physics, includes no file format library (yaml-cpp, nlohmann-json) and no Boost:
   the simulator reads and writes no file, and builds with Eigen alone.

Prints every include that breaks a rule, with its file and line, and exits 1 if there is one.

    scripts/check_includes.py [REPO]
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))

# Who may include whom (a folder always includes itself).
SHARED = {"model", "io", "reports", "datasets", "distributed"}
BELOW = {
    "model": set(),
    "distributed": set(),
    "io": {"model"},
    "reports": {"model", "io"},
    "datasets": {"model", "io"},
    "estimation": {"model", "io"},
    "verification": {"model", "io", "reports"},
    "fitting": {"model", "io", "reports", "datasets", "distributed"},
    "sensitivity": {"model", "io", "reports", "distributed"},
    "python": SHARED | {"estimation", "verification", "fitting", "sensitivity"},
    "apps": SHARED | {"estimation", "verification", "fitting", "sensitivity"},
}
FORMATS = re.compile(r'#include\s*<(yaml-cpp|nlohmann|boost)/')
SUBSIM = re.compile(r'#include\s*"([a-z_]+)/([a-z_0-9]+)\.h"')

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
            physics = room == "model"
            with open(path, encoding="utf-8") as f:
                for no, line in enumerate(f, 1):
                    m = SUBSIM.search(line)
                    if m:
                        checked += 1
                        folder, header = m.group(1), m.group(2)
                        if folder in BELOW and folder != room and folder not in BELOW[room]:
                            bad.append("%s:%d: %s/ includes %s/%s.h, a room above it" % (rel, no, room, folder, header))
                    if physics and FORMATS.search(line):
                        checked += 1
                        bad.append("%s:%d: the physics includes a file format library or Boost (%s)" % (rel, no, line.strip()))

for b in bad:
    print(b)
print("includes: %d checked, %d break the rooms' rules" % (checked, len(bad)))
sys.exit(1 if bad else 0)
