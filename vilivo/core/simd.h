// The SIMD target the kernels run on. Every kernel is written once with Google Highway and
// compiled for each target this build knows (x86: SSE4, AVX2, AVX-512 and scalar; Arm: NEON and
// scalar; see the top-level CMakeLists.txt); at run time Highway dispatches to the best one
// the CPU has. All targets give the same bytes (docs/renderer.md, "Determinism"), so the choice is
// one of speed only: a benchmark or a test may pin a target to measure or compare it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vilivo {

// One compiled target: Highway's bit for it and its lower-case name ("avx3" is AVX-512).
struct SimdTarget {
  int64_t bit = 0;
  std::string name;
};

// The targets compiled into this build that the CPU can run, best first; the last is "scalar".
std::vector<SimdTarget> supportedSimdTargets();

// The target dispatch picks now.
SimdTarget currentSimdTarget();

// Runs the kernels on the named target (one of supportedSimdTargets()'s names, or "best" for
// Highway's own choice) from now on, in every thread. Throws InputError naming the targets there
// are when the name is not one of them.
// `source` and `field` name where the name came from in that error.
void selectSimdTarget(const std::string& name, const std::string& source = "", const std::string& field = "SIMD target");

// selectSimdTarget(VILIVO_SIMD_TARGET) when that environment variable is set (the benchmarks and
// the command line call it first thing).
void selectSimdTargetFromEnvironment();

// Subnormal floats flushed to zero, as inputs and as results, in the calling thread (the
// renderer's tracing threads: Embree's traversal is slow on them). The same on x86 (MXCSR's FTZ
// and DAZ) and on aarch64 (FPCR.FZ), so the bytes stay the same across the two.
void flushDenormalsInThisThread();

// Pins a target for a scope (tests): the target before it is restored on exit.
class ScopedSimdTarget final {
 public:
  explicit ScopedSimdTarget(const SimdTarget& target);
  ~ScopedSimdTarget();
  ScopedSimdTarget(const ScopedSimdTarget&) = delete;
  ScopedSimdTarget& operator=(const ScopedSimdTarget&) = delete;

 private:
  int64_t previous_mask_;
};

// f(target) once with each supported target pinned, best first, scalar last (the tests that
// compare every target's bytes with the scalar ones; the benchmarks' per-target tables).
template <class F>
void forEachSimdTarget(F&& f) {
  for (const SimdTarget& t : supportedSimdTargets()) {
    const ScopedSimdTarget pinned(t);
    f(t);
  }
}

}  // namespace vilivo
