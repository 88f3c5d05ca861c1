#!/usr/bin/env bash
# Configures and builds ViLiVO. Usage: scripts/build.sh [BUILD_DIR] [--aarch64] [extra cmake args...]
# Default: build/ in Release. Uses Ninja when present, all cores (VILIVO_BUILD_JOBS=N: N jobs).
# --aarch64: cross-compiles for arm64 with cmake/aarch64-linux-gnu.cmake, against the sysroot of
# scripts/install-cross-aarch64.sh ($VILIVO_AARCH64_SYSROOT, default /opt/vilivo-aarch64-sysroot);
# ctest then runs the tests under qemu-aarch64. E.g. scripts/build.sh build-aarch64 --aarch64
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build}"
shift || true
args=()
cross=()
for a in "$@"; do
  if [ "$a" = "--aarch64" ]; then
    cross=(-DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/aarch64-linux-gnu.cmake" -DVILIVO_BUILD_FUZZERS=OFF)
  else
    args+=("$a")
  fi
done
gen=()
if command -v ninja >/dev/null 2>&1; then gen=(-G Ninja); fi
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S . -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release "${cross[@]}" "${args[@]}" >/dev/null
else
  cmake -S . -B "$dir" "${args[@]}" >/dev/null
fi
cmake --build "$dir" -j "${VILIVO_BUILD_JOBS:-$(nproc)}"
