#!/usr/bin/env bash
# Installs every Debian package tofir needs (the list below; docs/architecture.md says which layer
# uses what). Idempotent: packages that are already present are skipped, and nothing is done
# when all are there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libembree-dev libtbb-dev
  libmujoco-dev libqhull-dev libosmesa6-dev
  libopencv-dev libeigen3-dev
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libnanoflann-dev libssl-dev
  liblbfgs-dev zlib1g-dev
  gnuplot-nox clang-format clang-tidy
  clang-14 libclang-rt-14-dev  # libFuzzer and its sanitizers (scripts/fuzz.sh)
  python3-numpy python3-scipy python3-sklearn python3-opencv python3-open3d

)
# Node.js runs the glTF validator; a machine may already carry its own Node.js with npm (e.g.
# nodesource), whose package conflicts with Debian's npm, so Debian's is added only when absent.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Khronos glTF validator runs from a test; it comes from the npm registry into a folder of
# ours (ignored by git), pinned so CI sees the same validator every time.
root=$(cd "$(dirname "$0")/.." && pwd)
tools="$root/.tools/gltf-validator"
if [ ! -x "$tools/node_modules/.bin/gltf-validator" ] && [ ! -f "$tools/node_modules/gltf-validator/package.json" ]; then
  mkdir -p "$tools"
  (cd "$tools" && npm install --silent --no-audit --no-fund gltf-validator@2.0.0-dev.3.10 >/dev/null) ||
    echo "install-deps: warning: could not install gltf-validator from npm" >&2
fi
# The MCAP and ROS 2 message readers that read `tofir export-mcap` files back in a test
# (tests/tools/check_mcap.js), pinned the same way.
readers="$root/.tools/mcap-readers"
if [ ! -f "$readers/node_modules/@foxglove/rosmsg2-serialization/package.json" ]; then
  mkdir -p "$readers"
  (cd "$readers" && npm install --silent --no-audit --no-fund @mcap/core@2.2.2 \
    @foxglove/rosmsg2-serialization@3.1.0 @foxglove/rosmsg-msgs-common@3.2.3 \
    @foxglove/rosmsg@5.0.5 >/dev/null) ||
    echo "install-deps: warning: could not install the MCAP readers from npm" >&2
fi
echo "install-deps: all dependencies present"
