#include "vilivo/core/simd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <thread>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

// This build knows a vector target for the CPU it runs on and the scalar fallback; they are
// listed best first and each can be pinned, and "best" lifts the pin.
TEST(SimdTest, ListsPinsAndRestoresTargets) {
  const std::vector<SimdTarget> targets = supportedSimdTargets();
  ASSERT_GE(targets.size(), 2u);
  EXPECT_EQ(targets.back().name, "scalar");
  for (size_t i = 1; i < targets.size(); ++i) EXPECT_GT(targets[i].bit, targets[i - 1].bit);  // better first
  const SimdTarget best = currentSimdTarget();
  EXPECT_EQ(best.name, targets.front().name);
  for (const SimdTarget& t : targets) {
    {
      const ScopedSimdTarget pinned(t);
      EXPECT_EQ(currentSimdTarget().name, t.name);
      EXPECT_EQ(supportedSimdTargets().size(), targets.size());  // the pin hides nothing
    }
    EXPECT_EQ(currentSimdTarget().name, best.name);
  }
  selectSimdTarget("scalar");
  EXPECT_EQ(currentSimdTarget().name, "scalar");
  selectSimdTarget("best");
  EXPECT_EQ(currentSimdTarget().name, best.name);
}

TEST(SimdTest, AnUnknownTargetIsAnInputErrorNamingTheChoices) {
  try {
    selectSimdTarget("avx9");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'avx9'"), std::string::npos) << e.what();
    EXPECT_NE(e.expected().find("scalar"), std::string::npos) << e.what();
  }
  EXPECT_EQ(currentSimdTarget().name, supportedSimdTargets().front().name);  // unchanged
  ::setenv("VILIVO_SIMD_TARGET", "sse9", 1);
  try {
    selectSimdTargetFromEnvironment();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "VILIVO_SIMD_TARGET");
  }
  ::setenv("VILIVO_SIMD_TARGET", "scalar", 1);
  selectSimdTargetFromEnvironment();
  EXPECT_EQ(currentSimdTarget().name, "scalar");
  ::unsetenv("VILIVO_SIMD_TARGET");
  selectSimdTarget("best");
}

// Subnormal results and inputs become zero in the thread that asks for it (the renderer's).
TEST(SimdTest, FlushesDenormalsInTheCallingThread) {
  volatile float tiny = std::numeric_limits<float>::min();  // the smallest normal
  volatile float half = 0.5f;
  float before = 0.0f, after = 1.0f;
  std::thread([&] {
    before = tiny * half;  // subnormal, kept
    flushDenormalsInThisThread();
    after = tiny * half;
  }).join();
  EXPECT_GT(before, 0.0f);
  EXPECT_EQ(after, 0.0f);
  EXPECT_GT(tiny * half, 0.0f);  // this thread's mode is untouched
}

}  // namespace
}  // namespace vilivo
