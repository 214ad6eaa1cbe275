#!/usr/bin/env bash
# The whole test suite under AddressSanitizer, UndefinedBehaviorSanitizer and LeakSanitizer
# (docs/testing.md "Sanitizers"): builds build-asan with -DTOFIR_SANITIZE=ON, runs every ctest
# with any sanitizer report failing its test, and prints the result and the time taken.
# LeakSanitizer ignores only the third-party leaks listed in scripts/lsan.supp.
# Usage: scripts/sanitize.sh [ctest arguments, e.g. -R Scenario]   (BUILD, JOBS override)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build-asan}
jobs=${JOBS:-2}
start=$(date +%s)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTOFIR_SANITIZE=ON >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
status=0
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 1500 "$@") || status=$?
end=$(date +%s)
result=$([ "$status" -eq 0 ] && echo passed || echo failed)
echo "sanitize: $result (build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s)"
exit "$status"
