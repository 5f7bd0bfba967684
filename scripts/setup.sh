#!/usr/bin/env bash
# Installs what cutfold needs (Debian 12 packages), unpacks CGAL's data set,
# configures and builds: the targets named as arguments (the demo: the
# command and the library it links), or everything (the tests, benchmarks
# and Python module too). Safe to run again: it only does what is missing.
#   bash scripts/setup.sh [TARGET...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CUTFOLD_BUILD_DIR:-$root/build}"

packages=(build-essential cmake ccache libcgal-dev libcgal-demo libgmp-dev
          libmpfr-dev libsuitesparse-dev libboost-dev libboost-graph-dev libeigen3-dev libpng-dev
          libgtest-dev googletest libbenchmark-dev libcli11-dev
          nlohmann-json3-dev python3 python3-dev python3-numpy python3-pytest python3-pybind11 pybind11-dev
          libtinyobjloader-dev
          # three.js, which every viewer page (--viewer) inlines
          libjs-three
          # OpenBLAS (threaded): the BLAS under CHOLMOD's supernodal factorizations
          # of large surfaces, which Debian's alternatives then pick over the
          # reference BLAS (docs/decisions.md, "BLAS")
          libopenblas0-pthread)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq \
    --no-install-recommends "${missing[@]}" >/dev/null
fi

# Optional, for the full build (the tests): Chromium, in which a test opens
# the viewer pages headless; the test skips, saying so, without it.
if (($# == 0)) && ! command -v chromium >/dev/null 2>&1; then
  echo "setup: installing chromium (optional: the viewer pages' browser test)" >&2
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  install_chromium() {
    DEBIAN_FRONTEND=noninteractive timeout 900 "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
      chromium >/dev/null 2>&1
  }
  install_chromium || { "${sudo_cmd[@]}" apt-get update -qq >/dev/null 2>&1 && install_chromium; } \
    || echo "setup: chromium could not be installed; the viewer pages' browser test will skip" >&2
fi

mkdir -p "$build"
# Optional: the Khronos glTF validator (npm), which a morph test runs on the
# written .glb; the test skips, saying so, when Node or the package is missing.
if command -v npm >/dev/null 2>&1 && [[ ! -d "$build/node/node_modules/gltf-validator" ]]; then
  mkdir -p "$build/node"
  (cd "$build/node" && timeout 300 npm install --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 >/dev/null 2>&1) \
    || echo "setup: the glTF validator (npm gltf-validator) could not be installed; its test will skip" >&2
fi
if [[ ! -d "$build/cgal-data/data/meshes" ]]; then
  tarball=/usr/share/doc/libcgal-demo/data.tar.gz
  mkdir -p "$build/cgal-data"
  tar -xzf "$tarball" -C "$build/cgal-data" data/meshes
fi

cmake_args=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release)
[[ "${CI:-}" == "true" ]] && cmake_args+=(-DCUTFOLD_WERROR=ON)
# The interpreter the Python module is for, when a new build folder is made
# (pip's build backend names its own; CMake otherwise takes Debian's python3).
[[ -n "${CUTFOLD_PYTHON:-}" && ! -f "$build/CMakeCache.txt" ]] && cmake_args+=("-DPython_EXECUTABLE=$CUTFOLD_PYTHON")
cmake "${cmake_args[@]}" >/dev/null
if (($# > 0)); then
  cmake --build "$build" -j2 --target "$@"
else
  cmake --build "$build" -j2
fi
