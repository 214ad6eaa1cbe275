#!/usr/bin/env bash
# The refactoring contract: the SHA-256 of every file that `tofir render`, `tofir run`,
# `tofir dataset` and `tofir calibrate` write for the shipped scenarios and dataset specs.
#
#   scripts/output-hashes.sh record [BUILD]   # writes tests/data/output_hashes.sha256
#   scripts/output-hashes.sh check  [BUILD]   # compares a build against that record
#
# `check` prints every file that differs, is missing or is new, and exits 1 when any does.
# Wall-clock timings go to stdout (--json), never into these files, so every file is hashed whole.
# About 90 seconds on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-check}
build=${2:-build}
tofir="$build/app/tofir"
record=tests/data/output_hashes.sha256
[ -x "$tofir" ] || { echo "output-hashes: $tofir not built (make tofir)" >&2; exit 2; }
case $mode in record|check) ;; *) echo "usage: $0 record|check [BUILD]" >&2; exit 2 ;; esac

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=$work/out
mkdir -p "$out"

step() { echo "output-hashes: $*" >&2; }
quiet() { "$@" >/dev/null 2>"$work/stderr" || { cat "$work/stderr" >&2; exit 1; }; }

for scenario in assets/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  [ "$name" = calibration ] && continue
  step "render $name"
  quiet "$tofir" render "$scenario" --time 1.5 --out "$out/render/$name"
  step "run $name"
  quiet "$tofir" run "$scenario" --duration 2 --rate 5 --out "$out/run/$name"
done
for spec in assets/datasets/*.yaml; do
  name=$(basename "$spec" .yaml)
  step "dataset $name"
  quiet "$tofir" dataset "$spec" --frames 3 --out "$out/dataset/$name"
done
step "calibrate"
quiet "$tofir" calibrate assets/scenarios/calibration.yaml --poses 4 --out "$out/calibrate"

(cd "$out" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) > "$work/hashes"
if [ "$mode" = record ]; then
  mkdir -p "$(dirname "$record")"
  cp "$work/hashes" "$record"
  step "recorded $(wc -l < "$record") files in $record"
  exit 0
fi
if diff <(sort -k2 "$record") <(sort -k2 "$work/hashes") > "$work/diff"; then
  step "all $(wc -l < "$record") files byte-identical to $record"
else
  step "differences from $record (< recorded, > this build):"
  cat "$work/diff" >&2
  exit 1
fi
