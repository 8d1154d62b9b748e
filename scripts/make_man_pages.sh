#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The manual pages of the subsim executable, from its own --help (help2man): subsim(1) and one
# subsim-COMMAND(1) per command that `subsim --help` lists, gzipped into OUT_DIR.
#
#   scripts/make_man_pages.sh SUBSIM_EXE OUT_DIR
set -euo pipefail
exe=$1
out=$2
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/see_also" <<'TXT'
[SEE ALSO]
The manual in /usr/share/doc/subsim: cli.md (every command and option, exit codes), formats.md
(the files), fitting.md, sensitivity.md, estimation.md, model.md and spec/ (the equations).
TXT
# A fixed date (the release's) keeps the pages reproducible.
export SOURCE_DATE_EPOCH=${SOURCE_DATE_EPOCH:-1797897600}
help2man --no-info --no-discard-stderr --name "submarine and UUV maneuvering: simulation, fits, sensitivity" \
  --include "$tmp/see_also" --output "$tmp/subsim.1" "$exe"
pages=(subsim.1)
while read -r cmd desc; do
  help2man --no-info --no-discard-stderr --help-option="$cmd --help" --name "$desc" --include "$tmp/see_also" \
    --output "$tmp/subsim-$cmd.1" "$exe"
  upper=$(tr '[:lower:]' '[:upper:]' <<< "subsim-$cmd")
  sed -i "s/^\.TH SUBSIM /.TH $upper /; 0,/^subsim \\\\- /s//subsim-$cmd \\\\- /" "$tmp/subsim-$cmd.1"
  pages+=("subsim-$cmd.1")
done < <("$exe" --help | sed -n '/^commands:/,/^$/p' | grep -E '^  [a-z]' | sed -E 's/^  ([a-z-]+) +/\1 /')
for p in "${pages[@]}"; do gzip -9n -c "$tmp/$p" > "$out/$p.gz"; done
echo "make_man_pages: ${#pages[@]} pages in $out"
