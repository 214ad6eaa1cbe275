#!/usr/bin/env bash
# Fails when a C++ file of the repository differs from clang-format's output (.clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.h' '*.cc' 2>/dev/null || find core scenes sensor_models sim detector eval app tests bench -name '*.h' -o -name '*.cc')
[ -n "$files" ] || exit 0
echo "$files" | xargs clang-format --dry-run --Werror
