#include "vilivo/backend/block_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "vilivo/backend/motion_prediction.h"
#include "vilivo/backend/odometry_check.h"
#include "vilivo/backend/scan_matcher.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo {
namespace {

Eigen::Matrix3d sampleCovariance(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : x) mean += v;
  mean /= static_cast<double>(x.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& v : x) c += (v - mean) * (v - mean).transpose();
  return c / static_cast<double>(x.size() - 1);
}

// The features' covariance is what the spread of the estimate over many noise draws says, and the
// point noise is recovered from the residuals.
TEST(BlockEstimate, FeatureCovarianceMatchesTheSpreadOfTheEstimate) {
  const SE2 T_true(0.8, -0.1, 0.05);
  std::vector<Eigen::Vector2d> p_cur;
  for (int i = 0; i < 60; ++i) {
    CounterRng r(1, RandomStream::kSceneGeneration, 0, 0, i);
    p_cur.emplace_back(-5.0 + 10.0 * r.uniform(), -3.0 + 6.0 * r.uniform());
  }
  const double sigma = 0.01;
  std::vector<Eigen::Vector3d> est;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  double sigma_sum = 0.0;
  const int trials = 600;
  for (int t = 0; t < trials; ++t) {
    std::vector<FeatureMatch> m;
    for (size_t i = 0; i < p_cur.size(); ++i) {
      CounterRng r(2, RandomStream::kSegmentationNoise, t, 0, i);
      m.push_back({T_true * p_cur[i] + sigma * Eigen::Vector2d(r.normal(), r.normal()), p_cur[i]});
    }
    const BlockEstimate b = featureBlock(m, 0.001, 1.0);
    ASSERT_TRUE(b.valid);
    est.push_back(poseDifference(b.T_kf_frame, T_true));
    predicted += b.covariance;
    sigma_sum += b.point_sigma;
  }
  predicted /= trials;
  const Eigen::Matrix3d measured = sampleCovariance(est);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(predicted(i, i) / measured(i, i), 1.0, 0.15) << i;
  EXPECT_NEAR(sigma_sum / trials, sigma, 0.001);
  // The inflation scales the covariance; the floor bounds the point noise from below.
  std::vector<FeatureMatch> exact;
  for (const auto& p : p_cur) exact.push_back({T_true * p, p});
  const BlockEstimate floored = featureBlock(exact, 0.005, 4.0);
  ASSERT_TRUE(floored.valid);
  EXPECT_DOUBLE_EQ(floored.point_sigma, 0.005);
  EXPECT_NEAR((floored.T_kf_frame.translation() - T_true.translation()).norm(), 0.0, 1e-9);
  EXPECT_FALSE(featureBlock({exact[0], exact[1]}, 0.005, 1.0).valid);
}

// Point-to-line residuals: a corridor (every line parallel) fixes no motion along it, so its block
// is invalid; a room's is valid, and its covariance matches the estimate's spread.
TEST(BlockEstimate, ScanBlockIsInvalidForACorridorAndCalibratedInARoom) {
  std::vector<ScanLineMatch> corridor;
  for (int i = 0; i < 100; ++i) {
    const double x = -5.0 + 0.1 * i;
    corridor.push_back({{x, 1.5}, {x, 1.5}, {0.0, 1.0}});
    corridor.push_back({{x, -1.5}, {x, -1.5}, {0.0, -1.0}});
  }
  EXPECT_FALSE(scanBlock(corridor, SE2(), 0.01, 1.0).valid);

  // A room: four walls, points with noise along the normals; the pose solved in closed form.
  const SE2 T_true(0.3, 0.1, 0.02);
  std::vector<Eigen::Vector3d> est;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<Eigen::Vector2d> p, q, n;
    int k = 0;
    for (const auto& [q0, n0, dir] : std::vector<std::tuple<Eigen::Vector2d, Eigen::Vector2d, Eigen::Vector2d>>{
             {{6, 0}, {-1, 0}, {0, 1}}, {{-5, 0}, {1, 0}, {0, 1}}, {{0, 4}, {0, -1}, {1, 0}}, {{0, -3}, {0, 1}, {1, 0}}}) {
      for (int i = -20; i <= 20; ++i) {
        CounterRng r(3, RandomStream::kSegmentationNoise, t, 0, k++);
        const Eigen::Vector2d w = q0 + 0.12 * i * dir + 0.02 * r.normal() * n0;  // a wall point, noisy
        p.push_back(T_true.inverse() * w);
        q.push_back(q0);
        n.push_back(n0);
      }
    }
    SE2 T;
    ASSERT_TRUE(solvePointToLine(p, q, n, &T));
    std::vector<ScanLineMatch> lines;
    for (size_t i = 0; i < p.size(); ++i) lines.push_back({p[i], q[i], n[i]});
    const BlockEstimate b = scanBlock(lines, T, 0.001, 1.0);
    ASSERT_TRUE(b.valid);
    est.push_back(poseDifference(T, T_true));
    predicted += b.covariance;
  }
  predicted /= trials;
  const Eigen::Matrix3d measured = sampleCovariance(est);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(predicted(i, i) / measured(i, i), 1.0, 0.2) << i;
}

TEST(BlockEstimate, MahalanobisDistanceOfPoses) {
  const Eigen::Matrix3d cov = Eigen::Vector3d(0.01, 0.04, 0.0001).asDiagonal();
  EXPECT_NEAR(mahalanobis2(SE2(0.1, 0.0, 0.0), SE2(), cov), 1.0, 1e-12);
  EXPECT_NEAR(mahalanobis2(SE2(0.0, 0.4, 0.0), SE2(), cov), 4.0, 1e-12);
  EXPECT_NEAR(mahalanobis2(SE2(0.0, 0.0, M_PI - 0.005), SE2(0.0, 0.0, -M_PI + 0.005), cov), 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(mahalanobis2(SE2(0.1, 0.0, 0.0), SE2(), Eigen::Matrix3d::Zero())));
}

// The odometry's covariance against Monte Carlo: CAN of arcs driven with scale errors and steering
// biases drawn with the model's standard deviations, integrated by the motion prediction; the
// model's covariance less its floors matches the spread of the end poses.
TEST(OdometryCheck, CovarianceFollowsTheCanNoiseModel) {
  const double L = 2.8;
  OdometryNoiseModel model;
  model.translation_floor = 0.0;
  model.rotation_floor = 0.0;
  for (const double speed : {1.0, -0.6}) {
    for (const double steer : {0.0, 0.15}) {
      std::vector<Eigen::Vector3d> ends;
      SE2 nominal;
      const double duration = 1.5;
      for (int t = 0; t <= 1000; ++t) {
        CounterRng r(4, RandomStream::kCanOdometry, t);
        const double scale = t == 0 ? 0.0 : model.speed_scale_sigma * r.normal();
        const double bias = t == 0 ? 0.0 : model.steering_bias_sigma_deg * M_PI / 180.0 * r.normal();
        std::vector<CanSample> can;
        for (int i = 0; i <= 60; ++i) can.push_back({i / 30.0, speed * (1.0 + scale), steer + bias, 0.0});
        const SE2 end = MotionPrediction(can, L).relative(0.0, duration);
        if (t == 0) {
          nominal = end;
        } else {
          ends.push_back(poseDifference(end, nominal));
        }
      }
      const Eigen::Matrix3d measured = sampleCovariance(ends);
      const Eigen::Matrix3d predicted = odometryCovariance(nominal, L, model);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(std::sqrt(predicted(i, i)), std::sqrt(measured(i, i)), 0.1 * std::sqrt(measured(i, i)) + 1e-5)
            << "speed " << speed << " steer " << steer << " axis " << i;
    }
  }
  // The floors add to the diagonal; a longer interval is less certain.
  OdometryNoiseModel floored;
  const Eigen::Matrix3d c0 = odometryCovariance(SE2(), L, floored);
  EXPECT_NEAR(c0(0, 0), floored.translation_floor * floored.translation_floor, 1e-15);
  EXPECT_NEAR(c0(2, 2), floored.rotation_floor * floored.rotation_floor, 1e-15);
  EXPECT_GT(odometryCovariance(SE2(3.0, 0.0, 0.0), L, floored).trace(),
            odometryCovariance(SE2(1.0, 0.0, 0.0), L, floored).trace());
}

}  // namespace
}  // namespace vilivo
