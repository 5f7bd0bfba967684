#!/bin/bash
# Regenerates the pictures README.md and docs/ show: docs/images/elk.png and
# elk.drawing.png (cutfold texture elk.off, the defaults) and
# docs/images/cow-bull.frames.png (cow.off -> bull.off, seamless, the
# landmarks of benchmarks/landmarks/cow-bull.txt, ten frames, the defaults
# otherwise).
#
#     bash benchmarks/pictures.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
data=$build/cgal-data/data/meshes
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/cutfold" morph "$data/cow.off" "$data/bull.off" --landmarks "$root/benchmarks/landmarks/cow-bull.txt" \
  --out "$tmp/cow-bull" > /dev/null
"$build/cutfold" texture "$data/elk.off" --out "$tmp/elk" > /dev/null
mkdir -p "$root/docs/images"
cp "$tmp/elk/elk.png" "$tmp/elk/elk.drawing.png" "$root/docs/images/"
echo "wrote docs/images/elk.png, docs/images/elk.drawing.png"
cp "$tmp/cow-bull/cow-bull.frames.png" "$root/docs/images/cow-bull.frames.png"
echo "wrote docs/images/cow-bull.frames.png"
