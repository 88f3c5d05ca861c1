#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for
# FUZZ_SECONDS (default 20): the glTF loader on tests/data/gltf/ plus its own corpus from earlier
# runs (build-fuzz/corpus), and the dataset's PNG decoder, differentially against OpenCV, on
# tests/data/png-fuzz/ (build-fuzz/corpus-png). A crash, sanitizer report or unexpected exception
# fails the script; libFuzzer leaves the input as build-fuzz/crash-* (replay: the target with FILE,
# build-fuzz/sim/scene/gltf_loader_fuzz or build-fuzz/vilivo/dataset/png_decoder_fuzz).
# Usage: scripts/fuzz.sh   (env: FUZZ_SECONDS, FUZZ_JOBS)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
dir=build-fuzz
cxx="$(command -v clang++-14 || command -v clang++)"
gen=()
if command -v ninja >/dev/null 2>&1; then gen=(-G Ninja); fi
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S . -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
    -DVILIVO_BUILD_FUZZERS=ON -DVILIVO_BUILD_TESTS=OFF -DVILIVO_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$dir" --target gltf_loader_fuzz png_decoder_fuzz -j "${FUZZ_JOBS:-$(nproc)}"

corpus="$dir/corpus"
mkdir -p "$corpus"
seeds=(tests/data/gltf/*.gltf tests/data/gltf/*.glb)
cp -n "${seeds[@]}" "$corpus"/ 2>/dev/null || true
# The fuzzer's files (input copies, external buffers and images it asks for) go in a scratch dir.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
TMPDIR="$work" "$dir/sim/scene/gltf_loader_fuzz" "$corpus" \
  -dict=sim/scene/gltf_loader_fuzz.dict -max_total_time="${FUZZ_SECONDS:-20}" -max_len=65536 \
  -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$dir/" -print_final_stats=1

png_corpus="$dir/corpus-png"
mkdir -p "$png_corpus"
cp -n tests/data/png-fuzz/*.bin "$png_corpus"/ 2>/dev/null || true
"$dir/vilivo/dataset/png_decoder_fuzz" "$png_corpus" -max_total_time="${FUZZ_SECONDS:-20}" -max_len=16384 \
  -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$dir/" -print_final_stats=1
