#!/usr/bin/env bash
# Builds once with AddressSanitizer + UndefinedBehaviorSanitizer and runs the unit tests under them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVILIVO_SANITIZE=ON \
  -DVILIVO_BUILD_BENCHMARKS=OFF
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-asan
ctest --output-on-failure -j "$(nproc)" -LE "e2e|browser"
