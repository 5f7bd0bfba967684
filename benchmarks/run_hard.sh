#!/usr/bin/env bash
# Builds and runs the hard-input benchmark; prints the Markdown tables.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh" >/dev/null
cmake --build "${CUTFOLD_BUILD_DIR:-$root/build}" -j2 --target bench_hard >/dev/null
"${CUTFOLD_BUILD_DIR:-$root/build}/benchmarks/bench_hard"
