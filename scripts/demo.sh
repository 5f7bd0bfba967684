#!/usr/bin/env bash
# Sets up, builds the command (only it and the library: the tests,
# benchmarks and Python module are built by scripts/test.sh), and runs
# `cutfold texture` on the built-in two-holed torus.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh" cutfold_cli
out="${1:-$root/out/demo}"
"${CUTFOLD_BUILD_DIR:-$root/build}/cutfold" texture --out "$out"
echo "demo: results are in $out (double-torus.obj, .mtl, texture, .png picture, .certificate.json)"
