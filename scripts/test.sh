#!/usr/bin/env bash
# Sets up, builds, and runs the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cd "${CUTFOLD_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j2 "$@"
