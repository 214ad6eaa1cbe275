#!/usr/bin/env bash
# Runs the libFuzzer harnesses (fuzz/, docs/testing.md "Fuzzing") for a given time each.
# Usage: scripts/fuzz.sh [--seconds N] [harness...]     (default: 60 s each, every harness in
# fuzz/seeds.txt). Builds build-fuzz with clang-14 when needed; each harness's corpus,
# build-fuzz/corpus/<harness>/ (ignored by git, kept between runs), starts from the seeds of
# fuzz/seeds.txt (gzip files also decompressed) and the regression inputs of
# tests/data/fuzz/<harness>/. Every input is bounded (-max_len), every run to -rss_limit_mb=2048
# and -timeout=10 s per input. A crash, timeout, out-of-memory or leak is copied into
# tests/data/fuzz/<harness>/ (then replayed by ctest fuzz_replay_<harness>) and fails the script.
# Prints the executions per harness as JSON at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
harnesses=()
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) seconds=${2:?--seconds needs a number}; shift 2 ;;
    -h | --help) sed -n '2,10p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) harnesses+=("$1"); shift ;;
  esac
done
[[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds must be a positive integer" >&2; exit 2; }
known=$(grep -v '^#' fuzz/seeds.txt | awk 'NF { print $1 }')
[ ${#harnesses[@]} -gt 0 ] || mapfile -t harnesses <<< "$known"
for h in "${harnesses[@]}"; do
  grep -qx "$h" <<< "$known" || { echo "fuzz.sh: unknown harness '$h' (fuzz/seeds.txt)" >&2; exit 2; }
done

build=build-fuzz
max_len=65536  # bytes; the largest seed that is no model file is about 16 kB
if [ ! -f "$build/build.ninja" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTOFIR_FUZZ=ON >/dev/null
fi
cmake --build "$build" -j "${JOBS:-2}" --target "${harnesses[@]/#/fuzz_}"

# Copies the seeds of harness $1 (and their decompressed forms) into folder $2.
seed_corpus() {
  local h=$1 corpus=$2 pattern path
  mkdir -p "$corpus"
  for pattern in $(awk -v h="$h" '$1 == h { $1 = ""; print }' fuzz/seeds.txt) "tests/data/fuzz/$h"; do
    for path in $pattern; do
      [ -e "$path" ] || continue
      find "$path" -type f | while read -r f; do
        local name
        name=$(echo "$f" | tr '/' '_')
        cp "$f" "$corpus/$name"
        case $f in *.gz) gzip -dc "$f" > "$corpus/${name%.gz}" ;; esac
      done
    done
  done
}

export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export TOFIR_ASSETS="$PWD/assets"
status=0
json="{\"seconds_each\": $seconds, \"harnesses\": {"
total=0
sep=""
for h in "${harnesses[@]}"; do
  corpus=$build/corpus/$h
  artifacts=$build/artifacts/$h
  log=$build/logs/$h.log
  seed_corpus "$h" "$corpus"
  rm -rf "$artifacts"
  mkdir -p "$artifacts" "$(dirname "$log")"
  result=ok
  "$build/fuzz/fuzz_$h" "$corpus" -max_total_time="$seconds" -max_len="$max_len" \
    -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    > "$log" 2>&1 || result=failed
  runs=$(awk '/stat::number_of_executed_units:/ { print $2 }' "$log" | tail -1)
  runs=${runs:-0}
  found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' \
    -o -name 'leak-*' \) | sort)
  if [ -n "$found" ] || [ "$result" != ok ]; then
    result=failed
    status=1
    mkdir -p "tests/data/fuzz/$h"
    for f in $found; do cp "$f" "tests/data/fuzz/$h/"; done
    echo "fuzz.sh: $h failed (log $log); inputs copied to tests/data/fuzz/$h/:" $found >&2
  fi
  echo "fuzz.sh: $h: $runs executions in $seconds s, $result" >&2
  json+="$sep\"$h\": {\"executions\": $runs, \"result\": \"$result\"}"
  sep=", "
  total=$((total + runs))
done
json+="}, \"total_executions\": $total, \"result\": \"$([ $status -eq 0 ] && echo ok || echo failed)\"}"
echo "$json"
exit $status
