#include "vilivo/core/simd.h"

#include <hwy/highway.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

// The pinned target's bit (0: none, Highway chooses). Highway's own mock holds the same; this
// copy lets supportedSimdTargets() lift the mock to see what the CPU has and put it back.
std::atomic<int64_t> pinned{0};

std::string lowerName(int64_t bit) {
  std::string s = hwy::TargetName(bit);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void pin(int64_t bit) {
  pinned = bit;
  hwy::SetSupportedTargetsForTest(bit);  // 0 lifts the mock; either way the next dispatch re-chooses
}

}  // namespace

std::vector<SimdTarget> supportedSimdTargets() {
  const int64_t was = pinned;
  if (was) hwy::SetSupportedTargetsForTest(0);
  std::vector<SimdTarget> out;
  for (int64_t bit : hwy::SupportedAndGeneratedTargets()) out.push_back({bit, lowerName(bit)});
  if (was) hwy::SetSupportedTargetsForTest(was);
  return out;  // Highway's bits: a lower bit is a better target
}

SimdTarget currentSimdTarget() {
  const int64_t mask = hwy::SupportedTargets() & HWY_TARGETS;
  const int64_t best = mask & -mask;
  return {best, lowerName(best)};
}

void selectSimdTarget(const std::string& name, const std::string& source, const std::string& field) {
  if (name == "best") {
    pin(0);
    return;
  }
  const std::vector<SimdTarget> targets = supportedSimdTargets();
  for (const SimdTarget& t : targets)
    if (t.name == name) {
      pin(t.bit);
      return;
    }
  std::string names;
  for (const SimdTarget& t : targets) names += t.name + ", ";
  throw InputError(source, field, "a SIMD target this build and CPU have: " + names + "or best", "'" + name + "'");
}

void selectSimdTargetFromEnvironment() {
  const char* name = std::getenv("VILIVO_SIMD_TARGET");
  if (!name || !*name) return;
  selectSimdTarget(name, "environment", "VILIVO_SIMD_TARGET");
}

void flushDenormalsInThisThread() {
#if defined(__x86_64__) || defined(__i386__)
  constexpr unsigned kFlushToZero = 1u << 15, kDenormalsAreZero = 1u << 6;
  __builtin_ia32_ldmxcsr(__builtin_ia32_stmxcsr() | kFlushToZero | kDenormalsAreZero);
#elif defined(__aarch64__)
  constexpr unsigned kFlushToZero = 1u << 24;
  __builtin_aarch64_set_fpcr(__builtin_aarch64_get_fpcr() | kFlushToZero);
#else
#error "flushDenormalsInThisThread: x86 and aarch64 only"
#endif
}

ScopedSimdTarget::ScopedSimdTarget(const SimdTarget& target) : previous_mask_(pinned) { pin(target.bit); }

ScopedSimdTarget::~ScopedSimdTarget() { pin(previous_mask_); }

}  // namespace vilivo
