#!/usr/bin/env bash
# CI's aarch64 job: cross-builds ViLiVO for arm64 (scripts/install-cross-aarch64.sh, build.sh
# --aarch64), runs the unit tests that exercise the SIMD kernels and the core under qemu-aarch64, and
# checks the aarch64 build against the x86 build on the determinism scene (the e2e garage's first
# straight, tests/data/e2e/garage-4s.yaml, at 320x200): its dataset (every file the same bytes but
# the camera images, which may differ in a few pixels: scripts/compare_datasets.py says how many)
# and the odometry's trajectories in all three modes on one dataset, the same bytes. Needs the
# native build in build/ (scripts/test.sh makes it).
#
#   bash scripts/test-aarch64.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
native="$root/build/bin/vilivo"
[ -x "$native" ] || { echo "test-aarch64: no native build at build/bin/vilivo (run scripts/test.sh first)" >&2; exit 2; }
bash scripts/install-cross-aarch64.sh
bash scripts/build.sh build-aarch64 --aarch64 -DVILIVO_BUILD_BENCHMARKS=OFF
sysroot="${VILIVO_AARCH64_SYSROOT:-/opt/vilivo-aarch64-sysroot}"
arm=(qemu-aarch64 -L "$sysroot")

# The unit tests under emulation (about 40x slower than native): the core (cameras, rigs, RNG,
# SIMD targets), the dataset codecs, the front end's kernels and the renderer's, each comparing
# every target the emulated CPU has (NEON, scalar) with scalar or with OpenCV. Left out: the
# e2e, CLI and browser labels (they start programs of the native machine, or take minutes natively),
# and the tests that render full scenes (minutes under emulation; the byte check below renders one).
echo "== aarch64 unit tests under qemu"
(cd build-aarch64 && ctest --output-on-failure -j "$(nproc)" -L unit \
   -R '^(Camera|Rig|CounterRng|Simd|FileIo|PathPolicy|Yaml|Se2|Tum|PngDecoder|PngEncoder|RunDeflate|ExactGrey|ExactResize|MaskedOrb|NoisySegmenter|RunComponents|BandedDistance|SurroundView|LaserScan|VirtualLidar|Texture|SensorModel|RendererTest|GroundCover)')

echo "== the determinism scene on x86 and on aarch64 (tests/data/e2e/garage-4s.yaml, 320x200)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scene=tests/data/e2e/garage-4s.yaml
"$native" sim "$scene" -o "$work/x86" --resolution 320x200 >/dev/null
"${arm[@]}" build-aarch64/bin/vilivo sim "$scene" -o "$work/arm" --resolution 320x200 >/dev/null
# Every file but the camera images (and the manifest and renderer.txt that describe them) must be
# the same bytes: labels, free space, CAN, ground truth. The images are compared pixel by pixel:
# Embree's traversal on Arm rounds differently from its x86 kernels in the last bits, which moves
# a ray at an edge onto the next triangle or a shadow ray past an edge now and then.
/usr/bin/python3 scripts/compare_datasets.py "$work/x86" "$work/arm" --max-rgb-pixel-share 1e-3 || status=1
# The odometry on the x86 dataset on both machines, all three modes: the same trajectories.
for mode in scan feature fused; do
  "$native" run "$work/x86" --mode "$mode" -o "$work/run-x86-$mode" >/dev/null
  "${arm[@]}" build-aarch64/bin/vilivo run "$work/x86" --mode "$mode" -o "$work/run-arm-$mode" >/dev/null
  for f in trajectory.tum keyframes.tum; do
    if cmp -s "$work/run-x86-$mode/$f" "$work/run-arm-$mode/$f"; then
      echo "odometry $mode: $f the same bytes on aarch64 and x86"
    else
      echo "odometry $mode: $f DIFFERS between aarch64 and x86"
      status=1
    fi
  done
done
exit "${status:-0}"
