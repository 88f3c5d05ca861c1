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

TEST(Statistics, PercentileIsTheNearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100, unsorted
  EXPECT_EQ(percentile(v, 0.5), 50.0);
  EXPECT_EQ(percentile(v, 0.99), 99.0);
  EXPECT_EQ(percentile(v, 0.991), 100.0);
  EXPECT_EQ(percentile(v, 1.0), 100.0);
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile({7.0}, 0.99), 7.0);
  EXPECT_THROW(percentile({}, 0.5), std::exception);
  EXPECT_THROW(percentile(v, 1.5), std::exception);
}

TEST(Statistics, EmptyHasNoSamples) {
  const ErrorStatistics s = computeStatistics({});
  EXPECT_EQ(s.num_samples, 0u);
  EXPECT_EQ(s.rmse, 0.0);
}

}  // namespace
}  // namespace vilivo::eval
