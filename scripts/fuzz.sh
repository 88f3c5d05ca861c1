#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for
# FUZZ_SECONDS (default 20): the glTF loader on tests/data/gltf/ plus its own corpus from earlier
# runs (build-fuzz/corpus), and the dataset's PNG decoder, differentially against OpenCV, on
# tests/data/png-fuzz/ (build-fuzz/corpus-png). A crash, sanitizer report or unexpected exception
# fails the script; libFuzzer leaves the input as build-fuzz/crash-* (replay: the target with FILE,
# build-fuzz/sim/scene/gltf_loader_fuzz or build-fuzz/vilivo/dataset/png_decoder_fuzz).
# The text parsers a user hands files to, each on seeds made here from committed files (corpora in
# build-fuzz/corpus-<target>): rig YAML and TUM (vilivo/core/text_inputs_fuzz, first byte picks
# the parser), scenario YAML (sim/trajectory/scenario_fuzz), CSM JSON scans
# (vilivo/frontend/laser_scan_fuzz), the dataset manifest (vilivo/dataset/manifest_fuzz), the
# surround-view tools' calibrations and the homography file (vilivo/frontend/calibration_fuzz) and a
# recording's CAN log (vilivo/dataset/recording_can_fuzz).
# Usage: scripts/fuzz.sh   (env: FUZZ_SECONDS, FUZZ_JOBS; a longer documented run: FUZZ_SECONDS=600)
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
targets=(gltf_loader_fuzz png_decoder_fuzz text_inputs_fuzz scenario_fuzz laser_scan_fuzz manifest_fuzz calibration_fuzz
  recording_can_fuzz)
cmake --build "$dir" --target "${targets[@]}" -j "${FUZZ_JOBS:-$(nproc)}"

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

# The text parsers. run_text TARGET: its corpus folder, FUZZ_SECONDS, inputs up to 16 KB.
run_text() {
  local target="$1" bin
  bin="$(find "$dir" -name "$target" -type f -perm -u+x | head -1)"
  "$bin" "$dir/corpus-$target" -max_total_time="${FUZZ_SECONDS:-20}" -max_len=16384 \
    -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$dir/$target-" -print_final_stats=1
}
mkdir -p "$dir"/corpus-{text_inputs_fuzz,scenario_fuzz,laser_scan_fuzz,manifest_fuzz,calibration_fuzz,recording_can_fuzz}
for f in scenes/rigs/*.yaml; do { printf '\0'; cat "$f"; } > "$dir/corpus-text_inputs_fuzz/rig-$(basename "$f")"; done
{ printf '\1'; printf '# timestamp tx ty tz qx qy qz qw\n0.0 0 0 0 0 0 0 1\n0.04 0.01 0 0 0 0 0.0005 1\n'; } \
  > "$dir/corpus-text_inputs_fuzz/trajectory.tum"
cp -n scenes/scenarios/*.yaml tests/data/e2e/*.yaml "$dir/corpus-scenario_fuzz"/ 2>/dev/null || true
printf '%s\n' '{"nrays": 3, "min_theta": -0.1, "max_theta": 0.1, "theta": [-0.1, 0, 0.1], "readings": [2.5, null, 3.1], "valid": [1, 0, 1], "odometry": [0, 0, 0], "estimate": [null, null, null], "true_pose": [1, 2, 0.5], "timestamp": [12, 40000]}' \
  > "$dir/corpus-laser_scan_fuzz/scan.json"
printf '%s\n' '{"format": "vilivo-dataset", "version": 1, "frames": 3, "rgb_format": "png", "scene_sha256": "00", "files": {}}' \
  > "$dir/corpus-manifest_fuzz/manifest.json"
# The surround-view tools' calibrations (first byte: 0 layout, 1 OpenCV FileStorage, 2 homography
# file) and a recording's CAN logs, from the corpus's files.
for f in tests/data/bad/layout/good.yaml tests/data/real-surround-view/layout.yaml; do
  { printf '\0'; cat "$f"; } > "$dir/corpus-calibration_fuzz/layout-$(basename "$(dirname "$f")")-$(basename "$f")"
done
for f in tests/data/bad/opencv/front.yaml tests/data/bad/opencv/skew.yaml; do
  { printf '\1'; cat "$f"; } > "$dir/corpus-calibration_fuzz/opencv-$(basename "$f")"
done
printf 'time,wheel_speed,yaw_rate_deg_s\n1700000000.0,1.5,2.0\n1700000000.1,1.5,2.5\n' > "$dir/corpus-recording_can_fuzz/can.csv"
printf 'timestamp,wheel_speed,steering_angle,yaw_rate\n0,0.5,0.01,0.002\n0.04,0.5,0.01,0.002\n' > "$dir/corpus-recording_can_fuzz/can4.csv"
for t in text_inputs_fuzz scenario_fuzz laser_scan_fuzz manifest_fuzz calibration_fuzz recording_can_fuzz; do run_text "$t"; done
