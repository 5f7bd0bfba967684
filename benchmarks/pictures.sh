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

# The viewer pages (docs/viewer.md), as headless Chromium draws them, when it
# is installed: docs/images/viewer-{texture,morph,patch,certify}.png.
browser=$(command -v chromium || true)
if [[ -z "$browser" ]]; then
  echo "no chromium: the viewer screenshots are not regenerated" >&2
  exit 0
fi
"$build/cutfold" texture "$data/elk.off" --out "$tmp/elk" --viewer > /dev/null
"$build/cutfold" morph "$data/cow.off" "$data/bull.off" --landmarks "$root/benchmarks/landmarks/cow-bull.txt" \
  --out "$tmp/cow-bull" --viewer > /dev/null
"$build/cutfold" patch "$data/elk.off" --out "$tmp/elk" --viewer --grid 30 > /dev/null
"$build/cutfold" texture "$data/elk.off" --out "$tmp/elk-sphere" --projection sphere > /dev/null
"$build/cutfold" certify "$tmp/elk-sphere/elk.obj" --viewer --out "$tmp/elk-sphere" > /dev/null || true
shot() {
  "$browser" --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --window-size=1200,700 \
    --virtual-time-budget=15000 --user-data-dir="$tmp/profile" --screenshot="$root/docs/images/$2" "$1" 2> /dev/null
  echo "wrote docs/images/$2"
}
shot "file://$tmp/elk/elk.html" viewer-texture.png
shot "file://$tmp/cow-bull/cow-bull.html?t=0.5" viewer-morph.png
shot "file://$tmp/elk/elk.patch.html" viewer-patch.png
shot "file://$tmp/elk-sphere/elk.certify.html" viewer-certify.png
