#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviour-
# Sanitizer, the mutation fuzzer with a large budget, and, where clang and
# libFuzzer are installed, each libFuzzer target for a while. One command:
#   bash scripts/sanitize.sh            (FUZZ_RUNS mutants per seed, default 20000;
#                                        FUZZ_SECONDS per libFuzzer target, default 60)
# Builds in build-asan/ (and build-fuzz/); run scripts/setup.sh first for the packages.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan="$root/build-asan"
runs="${FUZZ_RUNS:-20000}"
seconds="${FUZZ_SECONDS:-60}"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
data="$root/build/cgal-data/data/meshes"
[[ -d "$data" ]] || bash "$root/scripts/setup.sh"

start=$(date +%s)
cmake -S "$root" -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCUTFOLD_DATA_DIR="$data" >/dev/null
cmake --build "$asan" -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$asan" && ctest -j2 --output-on-failure)
echo "sanitize: test suite passed under ASan+UBSan in $(( $(date +%s) - start )) s"
t=$(date +%s)
CUTFOLD_FUZZ_RUNS="$runs" "$asan/tests/test_fuzz"
echo "sanitize: $runs mutants per seed under ASan+UBSan in $(( $(date +%s) - t )) s"

if command -v clang++ >/dev/null && ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  fuzz="$root/build-fuzz"
  cmake -S "$root" -B "$fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCUTFOLD_FUZZ=ON \
        -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer" \
        -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCUTFOLD_DATA_DIR="$data" >/dev/null
  cmake --build "$fuzz" -j2 --target fuzz_off fuzz_obj fuzz_ply fuzz_stl fuzz_uv fuzz_side
  corpus="$root/tests/fuzz/corpus"
  for kind in off obj ply stl uv side; do
    work="$fuzz/corpus-$kind"
    mkdir -p "$work"
    case $kind in
      uv) cp "$corpus"/*.uv.obj "$work"/ ;;
      side) cp "$corpus"/*.exact-uv.txt "$work"/ ;;
      obj) cp "$corpus"/cube.obj "$work"/ ;;
      *) cp "$corpus"/*."$kind" "$work"/ ;;
    esac
    "$fuzz/tests/fuzz_$kind" -max_total_time="$seconds" -max_len=65536 -artifact_prefix="$fuzz/crash-$kind-" "$work"
    echo "sanitize: libFuzzer fuzz_$kind ran $seconds s without a fault"
  done
else
  echo "sanitize: clang++ or libFuzzer not installed; libFuzzer targets skipped"
fi
echo "sanitize: all done in $(( $(date +%s) - start )) s"
