#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Every source file of the repository carries its licence line (ctest: Docs.LicenceHeaders):
`SPDX-License-Identifier: BSD-3-Clause` in its first two lines (after a #! line). Prints each
file without it and exits 1 if there is one.

    scripts/check_licence_headers.py [REPO]
"""
import os
import re
import subprocess
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
TAG = "SPDX-License-Identifier: BSD-3-Clause"
try:
    files = subprocess.check_output(["git", "-C", root, "ls-files", "--cached", "--others", "--exclude-standard"], text=True).split()
except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file below the root
    files = [os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs]
missing, checked = [], 0
for f in files:
    if f.startswith(("tests/fuzz/corpus/", "build")):
        continue
    if not (re.search(r"\.(cc|h|py|pyi|sh)$", f) or f.endswith(("CMakeLists.txt", ".cmake.in")) or f == ".ci/run"):
        continue
    path = os.path.join(root, f)
    if not os.path.isfile(path):
        continue
    checked += 1
    with open(path, encoding="utf-8") as fh:
        head = [fh.readline() for _ in range(2)]
    if not any(TAG in line for line in head):
        missing.append(f)
for f in missing:
    print("%s: no `%s` in its first lines" % (f, TAG))
print("licence headers: %d files checked, %d without" % (checked, len(missing)))
sys.exit(1 if missing else 0)
