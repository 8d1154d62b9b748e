#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Every C++ source of the repository in the house format (.clang-format, clang-format 14 as
# Debian 12 ships it): prints the files that differ and exits 1 if there is one. To format:
#   git ls-files '*.h' '*.cc' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh format > /dev/null
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.h' '*.cc')
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not in the house format (clang-format -i FILE): %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files in the house format ($(clang-format --version | head -1))"
