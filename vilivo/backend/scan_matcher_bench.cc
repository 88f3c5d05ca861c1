// Scan matcher speed on 360-ray scans of a garage bay: time per match with and without CSM's
// restart rule. Run: build/vilivo/backend/vilivo_backend_bench
#include <benchmark/benchmark.h>

#include "vilivo/backend/scan_matcher.h"
#include "vilivo/backend/synthetic_scan.h"

namespace {

using namespace vilivo;

void matchScans(benchmark::State& state, bool restart) {
  // Scans 0.3 m and 3 degrees apart with 2 cm range noise, as from one frame to the next
  // keyframe at parking speed; the guess is the odometry's, 5 cm and 0.5 degrees off.
  const SE2 T_W_ref(0.4, 0.2, 0.1), motion(0.3, 0.05, 0.05);
  const LaserScan ref = testing::roomScan(T_W_ref, 0.02, 1);
  const LaserScan sens = testing::roomScan(T_W_ref * motion, 0.02, 2);
  ScanMatcherParams p;
  p.restart = restart;
  const ScanMatcher matcher(p);
  const SE2 guess = motion * SE2(0.05, -0.02, 0.009);
  double err = 0;
  for (auto _ : state) {
    const ScanMatchResult r = matcher.match(ref, sens, guess);
    benchmark::DoNotOptimize(r.T_ref_sens);
    err = (r.T_ref_sens.translation() - motion.translation()).norm();
    if (!r.valid) state.SkipWithError("the match failed");
  }
  state.counters["error_m"] = err;
}

void BM_ScanMatchNoRestart(benchmark::State& s) { matchScans(s, false); }
void BM_ScanMatchRestart(benchmark::State& s) { matchScans(s, true); }
BENCHMARK(BM_ScanMatchNoRestart)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ScanMatchRestart)->Unit(benchmark::kMicrosecond);

}  // namespace

// main(): vilivo/core/bench_main.cc (VILIVO_SIMD_TARGET).
