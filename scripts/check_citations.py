#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Every citation of the specification in the tree resolves (ctest: Docs.CitationsResolve).

The code and the docs cite docs/spec/model.md as `spec §N` or `spec §N.M`, its ambiguity
resolutions as `AMBIG-NN`, and docs/spec/reference_data.md as `reference_data.md §N` (or
`reference data §N`). Each section cited must be a heading of that document, each AMBIG-NN must
be resolved in model.md §11 (a `**AMBIG-NN**` entry). Prints every citation that does not
resolve, with its file and line, and exits 1 if there is one.

    scripts/check_citations.py [REPO]
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
spec = os.path.join(root, "docs", "spec", "model.md")
ref = os.path.join(root, "docs", "spec", "reference_data.md")


def headings(path):
    """Section numbers of a markdown file's headings: "## 3.4 Title" -> "3.4"."""
    out = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"#{2,4}\s+(\d+(?:\.\d+)*)\.?\s", line)
            if m:
                out.add(m.group(1))
    return out


def ambiguities(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    start = text.find("## 11.")
    return set(re.findall(r"\*\*AMBIG-(\d+)\*\*", text[start:]))


spec_sections, ref_sections, ambig = headings(spec), headings(ref), ambiguities(spec)
SPEC = re.compile(r"spec\s+§\s?(\d+(?:\.\d+)*)")
REF = re.compile(r"reference[ _]data(?:\.md)?\s+§\s?(\d+(?:\.\d+)*)")
AMB = re.compile(r"AMBIG-(\d+)")
OUTSIDE = re.compile(r"(?:\.\./)*shared/(?:spec|data|seed)/")  # a document outside the repository
# What is read: the tree's own text files (not the build trees, not git's folder, not fuzz inputs).
SKIP_DIRS = {".git", "corpus"}
SKIP_PREFIX = ("build",)
EXT = (".cc", ".h", ".md", ".py", ".yaml", ".sh", ".txt", ".cmake", ".in")

bad, seen = [], 0
for d, dirs, files in os.walk(root):
    rel = os.path.relpath(d, root)
    dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not (rel == "." and x.startswith(SKIP_PREFIX))]
    for name in files:
        if not name.endswith(EXT) and name != "CMakeLists.txt":
            continue
        path = os.path.join(d, name)
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.readlines()
        except UnicodeDecodeError:
            continue
        for no, line in enumerate(lines, 1):
            where = "%s:%d" % (os.path.relpath(path, root), no)
            for m in SPEC.finditer(line):
                seen += 1
                s = m.group(1).rstrip(".")
                if s not in spec_sections:
                    bad.append("%s: spec §%s is not a section of docs/spec/model.md" % (where, s))
            for m in REF.finditer(line):
                seen += 1
                s = m.group(1).rstrip(".")
                if s not in ref_sections:
                    bad.append("%s: reference_data.md §%s is not a section of docs/spec/reference_data.md" % (where, s))
            for m in OUTSIDE.finditer(line):
                seen += 1
                bad.append("%s: `%s` is outside the repository (cite docs/spec/)" % (where, m.group(0)))
            for m in AMB.finditer(line):
                seen += 1
                if m.group(1) not in ambig and not (path == spec):
                    bad.append("%s: AMBIG-%s is not resolved in docs/spec/model.md §11" % (where, m.group(1)))

for b in bad:
    print(b)
print("citations: %d checked, %d do not resolve" % (seen, len(bad)))
sys.exit(1 if bad else 0)
