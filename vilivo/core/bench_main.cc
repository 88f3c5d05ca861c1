// The main() of every Google Benchmark program here: VILIVO_SIMD_TARGET pins the kernels' SIMD
// target (vilivo/core/simd.h) for the whole run, and the report's context names the target that
// ran, so that figures from two targets are never mistaken for one.
#include <benchmark/benchmark.h>

#include <iostream>

#include "vilivo/core/error.h"
#include "vilivo/core/simd.h"

int main(int argc, char** argv) {
  try {
    vilivo::selectSimdTargetFromEnvironment();
  } catch (const vilivo::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  benchmark::AddCustomContext("simd_target", vilivo::currentSimdTarget().name);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
