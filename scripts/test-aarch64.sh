#!/usr/bin/env bash
# CI's aarch64 job: cross-builds ViLiVO for arm64 (scripts/install-cross-aarch64.sh, build.sh
# --aarch64), runs the unit tests that exercise the SIMD kernels and the core under qemu-aarch64, and
# checks that the aarch64 build gives the x86 build's bytes for the determinism test scene
# (tests/data/e2e/garage-10s.yaml at 320x200): its dataset, and the odometry's trajectories in all
# three modes on one dataset. Needs the native build in build/ (scripts/test.sh makes it).
#
#   bash scripts/test-aarch64.sh            # VILIVO_AARCH64_FRAMES=N renders N frames (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
frames="${VILIVO_AARCH64_FRAMES:-30}"
bash scripts/install-cross-aarch64.sh
bash scripts/build.sh build-aarch64 --aarch64 -DVILIVO_BUILD_BENCHMARKS=OFF
sysroot="${VILIVO_AARCH64_SYSROOT:-/opt/vilivo-aarch64-sysroot}"
arm=(qemu-aarch64 -L "$sysroot")
native="$root/build/bin/vilivo"
[ -x "$native" ] || { echo "test-aarch64: no native build at build/bin/vilivo (run scripts/test.sh first)" >&2; exit 2; }

# The unit tests under emulation (about 40x slower than native): the core (cameras, rigs, RNG,
# SIMD targets), the dataset codecs, the front end's kernels and the renderer's, each comparing
# every target the emulated CPU has (NEON, SVE, scalar) with scalar or with OpenCV. Left out: the
# e2e, CLI and browser labels (they start programs of the native machine, or take minutes natively),
# and the tests that render full scenes (minutes under emulation; the byte check below renders one).
echo "== aarch64 unit tests under qemu"
(cd build-aarch64 && ctest --output-on-failure -j "$(nproc)" -L unit \
   -R '^(Camera|Rig|CounterRng|Simd|FileIo|PathPolicy|Yaml|Se2|Tum|PngDecoder|PngEncoder|RunDeflate|ExactGrey|ExactResize|MaskedOrb|NoisySegmenter|RunComponents|BandedDistance|SurroundView|LaserScan|VirtualLidar|Texture|SensorModel|RendererTest)')

echo "== the determinism scene on x86 and on aarch64 ($frames frames at 320x200)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scene=tests/data/e2e/garage-10s.yaml
"$native" sim "$scene" -o "$work/x86" --resolution 320x200 --frames "0:$frames" >/dev/null
"${arm[@]}" build-aarch64/bin/vilivo sim "$scene" -o "$work/arm" --resolution 320x200 --frames "0:$frames" >/dev/null
(cd "$work/x86" && find . -type f ! -name renderer.txt | sort | xargs sha256sum) > "$work/x86.sha256"
(cd "$work/arm" && find . -type f ! -name renderer.txt | sort | xargs sha256sum) > "$work/arm.sha256"
files=$(wc -l < "$work/x86.sha256")
if diff -q "$work/x86.sha256" "$work/arm.sha256" >/dev/null; then
  echo "dataset: all $files files the same bytes"
else
  differing=$(diff <(cut -c1-64 "$work/x86.sha256") <(cut -c1-64 "$work/arm.sha256") | grep -c '^<' || true)
  echo "dataset: $differing of $files files differ:"
  diff "$work/x86.sha256" "$work/arm.sha256" | grep '^>' | head -20
  status=1
fi
# The odometry on the x86 dataset on both machines (the renderer's bytes aside).
for mode in scan feature fused; do
  "$native" run "$work/x86" --mode "$mode" -o "$work/run-x86-$mode" >/dev/null
  "${arm[@]}" build-aarch64/bin/vilivo run "$work/x86" --mode "$mode" -o "$work/run-arm-$mode" >/dev/null
  for f in trajectory.tum keyframes.tum; do
    if cmp -s "$work/run-x86-$mode/$f" "$work/run-arm-$mode/$f"; then
      echo "odometry $mode: $f the same bytes"
    else
      echo "odometry $mode: $f differs"
      status=1
    fi
  done
done
exit "${status:-0}"
