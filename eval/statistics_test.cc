#include "eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vilivo::eval {
namespace {

TEST(Statistics, EvenCountFromTheDefinitions) {
  const ErrorStatistics s = computeStatistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.num_samples, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std, numpy's np.std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(Statistics, OddCountMedianIsTheMiddleSample) {
  const ErrorStatistics s = computeStatistics({10.0, -1.0, 3.0});
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.min, -1.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
}

TEST(Statistics, EmptyHasNoSamples) {
  const ErrorStatistics s = computeStatistics({});
  EXPECT_EQ(s.num_samples, 0u);
  EXPECT_EQ(s.rmse, 0.0);
}

}  // namespace
}  // namespace vilivo::eval
