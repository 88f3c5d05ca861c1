#include "eval/relative_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vilivo::eval {
namespace {

constexpr double kDeg = 180.0 / M_PI;

// A straight ground truth along x with one pose a metre: distances 0, 1, ..., n-1.
std::vector<Eigen::Isometry3d> straight(int n, double step = 1.0) {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = i * step;
    out.push_back(T);
  }
  return out;
}

// rpg's compute_comparison_indices_length scan, for one start.
long referenceEnd(const std::vector<double>& d, std::size_t idx, double L, double max_diff) {
  long best = -1;
  double err = max_diff;
  for (std::size_t i = idx; i < d.size(); ++i)
    if (std::abs(d[i] - (d[idx] + L)) < err) {
      best = long(i);
      err = std::abs(d[i] - (d[idx] + L));
    }
  return best;
}

TEST(RelativeError, DistancesAlongThePath) {
  const auto d = distancesAlongPath(straight(5, 0.5));
  ASSERT_EQ(d.size(), 5u);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[4], 2.0);
}

TEST(RelativeError, DefaultLengthsAreTruncatedNotRounded) {
  EXPECT_DOUBLE_EQ(truncateDecimals(12.349, 2), 12.34);
  EXPECT_DOUBLE_EQ(truncateDecimals(-1.239, 2), -1.23);
  // 37.129 m: 20 % = 7.4258 (rounds to 7.43, truncates to 7.42), 30 % = 11.1387 -> 11.13.
  const auto l = lengthsFromPercents(37.129, {10, 20, 30, 40, 50});
  ASSERT_EQ(l.size(), 5u);
  EXPECT_DOUBLE_EQ(l[0], 3.71);
  EXPECT_DOUBLE_EQ(l[1], 7.42);
  EXPECT_DOUBLE_EQ(l[2], 11.13);
  EXPECT_DOUBLE_EQ(l[3], 14.85);
  EXPECT_DOUBLE_EQ(l[4], 18.56);
}

TEST(RelativeError, SegmentEndIsClosestAlongPathWithinTwentyPercent) {
  std::vector<double> d;
  for (int i = 0; i <= 10; ++i) d.push_back(i);
  const auto e = segmentEnds(d, 3.0, 0.6);
  for (int i = 0; i <= 7; ++i) EXPECT_EQ(e[i], i + 3);
  for (int i = 8; i <= 10; ++i) EXPECT_EQ(e[i], -1);
  // Closest wins: 3.3 (0.3 off) over 2.0 (1.0 off).
  EXPECT_EQ(segmentEnds({0, 0.9, 2.0, 3.3}, 3.0, 0.6)[0], 3);
  // Within 0.2 L: 2.5 is 0.5 off (kept), 2.3 is 0.7 off (no segment).
  EXPECT_EQ(segmentEnds({0, 2.5}, 3.0, 0.6)[0], 1);
  EXPECT_EQ(segmentEnds({0, 2.3}, 3.0, 0.6)[0], -1);
  // Ties and repeated distances (a vehicle standing still) go to the lower index.
  EXPECT_EQ(segmentEnds({0, 2.5, 3.5}, 3.0, 0.6)[0], 1);
  EXPECT_EQ(segmentEnds({0, 3, 3, 3}, 3.0, 0.6)[0], 1);
  EXPECT_EQ(segmentEnds({0, 1, 1, 2.9, 2.9, 4}, 2.0, 0.4)[1], 3);
}

TEST(RelativeError, SegmentEndsMatchRpgsScanOnRandomPaths) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.0, 0.3);
  std::bernoulli_distribution stop(0.2);
  std::vector<double> d = {0.0};
  for (int i = 0; i < 600; ++i) d.push_back(d.back() + (stop(rng) ? 0.0 : step(rng)));
  for (double L : {0.5, 4.0, 17.3}) {
    const auto e = segmentEnds(d, L, 0.2 * L);
    for (std::size_t i = 0; i < d.size(); ++i) ASSERT_EQ(e[i], referenceEnd(d, i, L, 0.2 * L)) << i;
  }
}

TEST(RelativeError, ConstantScaleDriftGivesAKnownTranslationError) {
  // The estimate overestimates every step by 1 %: over L = 10 m the error is 0.1 m = 1 %.
  const auto gt = straight(101);
  const auto est = straight(101, 1.01);
  const RelativeErrorSamples r =
      relativeError(gt, est, distancesAlongPath(gt), 10.0, 1.0, Eigen::Matrix3d::Identity());
  // Starts 0..91: the start at 91 m ends at the last pose, 9 m on, within 0.2 L of 10 m; the
  // start at 92 m would end 8 m on, exactly 0.2 L short, which rpg's strict test rejects.
  ASSERT_EQ(r.size(), 92u);
  for (std::size_t k = 0; k < 91; ++k) {
    EXPECT_EQ(r.end[k], r.start[k] + 10);
    EXPECT_NEAR(r.trans_m[k], 0.1, 1e-9);
    EXPECT_NEAR(r.trans_perc[k], 1.0, 1e-8);
    EXPECT_NEAR(r.rot_deg[k], 0.0, 1e-9);
  }
  // The short last segment: 9 m driven, 0.09 m error, in percent of the nominal 10 m.
  EXPECT_EQ(r.end[91], 100u);
  EXPECT_NEAR(r.trans_m[91], 0.09, 1e-9);
  EXPECT_NEAR(r.trans_perc[91], 0.9, 1e-8);
  // With the sim3 scale 1/1.01 the estimate's relative translations become exact.
  const RelativeErrorSamples s =
      relativeError(gt, est, distancesAlongPath(gt), 10.0, 1.0 / 1.01, Eigen::Matrix3d::Identity());
  for (double v : s.trans_m) EXPECT_LT(v, 1e-9);
}

TEST(RelativeError, ConstantYawDriftGivesAKnownRotationError) {
  // The estimate drives the same 1 m steps but turns 0.002 rad a metre.
  const auto gt = straight(101);
  std::vector<Eigen::Isometry3d> est;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 101; ++i) {
    est.push_back(T);
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation().x() = 1.0;
    step.linear() = Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T = T * step;
  }
  const RelativeErrorSamples r =
      relativeError(gt, est, distancesAlongPath(gt), 20.0, 1.0, Eigen::Matrix3d::Identity());
  ASSERT_EQ(r.size(), 84u);  // starts 0..83: the last ends within 0.2 L (4 m) short
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r.end[k] != r.start[k] + 20) continue;
    EXPECT_NEAR(r.rot_deg[k], 0.04 * kDeg, 1e-9);
    EXPECT_NEAR(r.rot_deg_per_m[k], 0.04 * kDeg / 20.0, 1e-10);
    EXPECT_NEAR(r.yaw_deg[k], 0.04 * kDeg, 1e-9);
    EXPECT_NEAR(r.gravity_deg[k], 0.0, 1e-9);
    EXPECT_GT(r.trans_m[k], 0.0);
  }
}

TEST(RelativeError, PitchDriftIsAGravityError) {
  const auto gt = straight(51);
  std::vector<Eigen::Isometry3d> est;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 51; ++i) {
    est.push_back(T);
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation().x() = 1.0;
    step.linear() = Eigen::AngleAxisd(0.001, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T = T * step;
  }
  const RelativeErrorSamples r =
      relativeError(gt, est, distancesAlongPath(gt), 10.0, 1.0, Eigen::Matrix3d::Identity());
  ASSERT_GT(r.size(), 2u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r.end[k] != r.start[k] + 10) continue;
    EXPECT_NEAR(r.gravity_deg[k], 0.01 * kDeg, 1e-9);
    EXPECT_NEAR(r.yaw_deg[k], 0.0, 1e-9);
  }
}

TEST(RelativeError, FewerThanTwoSegmentsGiveNoSamples) {
  const auto I = Eigen::Matrix3d::Identity();
  const auto nine = straight(10);  // 9 m: L = 10 has one segment (0 -> 9 m), so none
  EXPECT_EQ(relativeError(nine, nine, distancesAlongPath(nine), 10.0, 1.0, I).size(), 0u);
  EXPECT_EQ(relativeError(nine, nine, distancesAlongPath(nine), 50.0, 1.0, I).size(), 0u);
  const auto ten = straight(11);  // 10 m: L = 9 starts at 0, 1 and 2 m (2 -> 10 m is 1 m short)
  EXPECT_EQ(relativeError(ten, ten, distancesAlongPath(ten), 9.0, 1.0, I).size(), 3u);
}

}  // namespace
}  // namespace vilivo::eval
