#!/usr/bin/env bash
# The layer rules of docs/architecture.md: a layer never includes a header from a layer that
# depends on it, io/ (generic file formats) includes core only, and detector/ includes core only
# (it must never see ground truth); loop/ (the closed-loop step) sits on detector and sim and
# never sees a sensor model or eval. Nothing includes the fuzz harnesses (fuzz/), which sit on
# top like app/.
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
check() {  # folder, forbidden layers...
  local dir=$1; shift
  [ -d "$dir" ] || return 0
  for layer in "$@"; do
    if grep -rnE "#include *[<\"]$layer/" "$dir" --include='*.h' --include='*.cc'; then
      echo "check-layers: $dir/ must not include $layer/" >&2
      status=1
    fi
  done
}
check core io scenes sensor_models sim detector loop eval app fuzz
check io scenes sensor_models sim detector loop eval app fuzz
check scenes sensor_models sim detector loop eval app fuzz
check sensor_models sim detector loop eval app fuzz
check sim sensor_models detector loop eval app fuzz
check detector io scenes sensor_models sim loop eval app fuzz
check loop io scenes sensor_models eval app fuzz
check eval app fuzz
check app fuzz
exit $status
