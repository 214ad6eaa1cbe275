#!/usr/bin/env bash
# Code shape figures for architecture work: the longest functions (universal-ctags' end lines),
# source files per folder, and the count of repeated 10-line blocks (the `duplicates` tool when
# it is on PATH).
#   scripts/code-metrics.sh [N]   # the N longest functions (default 15)
set -euo pipefail
cd "$(dirname "$0")/.."
top=${1:-15}
folders="core scenes sensor_models sim detector io eval app"

echo "## The $top longest functions (lines)"
# shellcheck disable=SC2086
ctags -R -x --_xformat='%{line} %{end} %{input} %{scope}::%{name}' --kinds-c++=f --languages=C++ \
    $(for f in $folders; do [ -d "$f" ] && echo "$f"; done) 2>/dev/null |
  awk '$2 > $1 { printf "%5d  %s:%d  %s\n", $2 - $1 + 1, $3, $1, $4 }' | sort -rn | head -n "$top"  || true  # head closes the pipe early

echo
echo "## Source files per folder (.h and .cc, including sub-folders)"
for f in $folders tests bench; do
  [ -d "$f" ] || continue
  printf "%-14s %4d files, largest single folder %d\n" "$f" \
    "$(find "$f" -name '*.h' -o -name '*.cc' | wc -l)" \
    "$(find "$f" \( -name '*.h' -o -name '*.cc' \) -printf '%h\n' | sort | uniq -c | sort -rn | awk 'NR==1{print $1}')"
done

if command -v duplicates >/dev/null; then
  echo
  echo "## Repeated blocks of 10 or more lines"
  duplicates --min-lines 10 --most 1 --seconds 120 | head -n 1 || true
fi
