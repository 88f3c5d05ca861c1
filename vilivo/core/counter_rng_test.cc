#include "vilivo/core/counter_rng.h"

#include <gtest/gtest.h>

#include <set>

namespace vilivo {
namespace {

TEST(CounterRngTest, SameKeySameDraws) {
  CounterRng a(42, RandomStream::kSensorNoise, 7, 2, 1234);
  CounterRng b(42, RandomStream::kSensorNoise, 7, 2, 1234);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_EQ(CounterRng(42, RandomStream::kSensorNoise, 7, 2, 1234).at(5),
            CounterRng(42, RandomStream::kSensorNoise, 7, 2, 1234).at(5));
}

TEST(CounterRngTest, PrefixGivesTheSameDraws) {
  const uint64_t p = CounterRng::prefix(42, RandomStream::kSensorNoise, 7, 2);
  for (uint64_t pixel : {0ull, 1ull, 99999ull})
    EXPECT_EQ(CounterRng::fromPrefix(p, pixel).at(3),
              CounterRng(42, RandomStream::kSensorNoise, 7, 2, pixel).at(3));
}

TEST(CounterRngTest, EveryKeyPartMatters) {
  const uint64_t base = CounterRng(1, RandomStream::kSensorNoise, 2, 3, 4).at(0);
  std::set<uint64_t> seen = {base};
  seen.insert(CounterRng(9, RandomStream::kSensorNoise, 2, 3, 4).at(0));
  seen.insert(CounterRng(1, RandomStream::kGyro, 2, 3, 4).at(0));
  seen.insert(CounterRng(1, RandomStream::kSensorNoise, 9, 3, 4).at(0));
  seen.insert(CounterRng(1, RandomStream::kSensorNoise, 2, 9, 4).at(0));
  seen.insert(CounterRng(1, RandomStream::kSensorNoise, 2, 3, 9).at(0));
  EXPECT_EQ(seen.size(), 6u);
}

TEST(CounterRngTest, UniformAndNormalMoments) {
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    CounterRng r(5, RandomStream::kSensorNoise, 0, 0, i);  // a fresh key per sample, as per pixel
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

}  // namespace
}  // namespace vilivo
