#include <gtest/gtest.h>

#include "vilivo/backend/keyframe_selector.h"
#include "vilivo/backend/local_bundle_adjustment.h"
#include "vilivo/backend/pose_solver.h"

namespace vilivo {
namespace {

std::vector<Eigen::Vector2d> groundPoints(int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(3.0 * std::cos(1.7 * i) + 1.0, 2.5 * std::sin(0.9 * i));
  return p;
}

TEST(PoseSolverTest, RecoversAKnownMotionFromFeaturesAndScan) {
  const SE2 truth(0.42, -0.11, 0.08);
  std::vector<FeatureMatch> f;
  for (const auto& p_kf : groundPoints(30)) f.push_back({p_kf, truth.inverse() * p_kf});
  std::vector<ScanLineMatch> s;
  for (int i = 0; i < 40; ++i) {
    // Lines in varied directions (tangents of one circle would leave the rotation free).
    const Eigen::Vector2d q(4.0 * std::cos(0.3 * i), 4.0 * std::sin(0.3 * i));
    const Eigen::Vector2d n(std::cos(1.1 * i), std::sin(1.1 * i));
    s.push_back({truth.inverse() * (q + 0.2 * Eigen::Vector2d(-n.y(), n.x())), q, n});
  }
  SE2 T;  // from the identity
  ASSERT_TRUE(solveRelativePose(f, s, PoseSolverParams{}, &T));
  EXPECT_NEAR(T.x(), truth.x(), 1e-6);
  EXPECT_NEAR(T.y(), truth.y(), 1e-6);
  EXPECT_NEAR(T.theta(), truth.theta(), 1e-7);
  // Scan only, features only: each alone fixes the motion here.
  SE2 Ts, Tf;
  ASSERT_TRUE(solveRelativePose({}, s, PoseSolverParams{}, &Ts));
  ASSERT_TRUE(solveRelativePose(f, {}, PoseSolverParams{}, &Tf));
  EXPECT_NEAR(Ts.theta(), truth.theta(), 1e-6);
  EXPECT_NEAR(Tf.x(), truth.x(), 1e-6);
}

TEST(PoseSolverTest, CauchyLossResistsGrossOutliers) {
  const SE2 truth(0.3, 0.0, 0.05);
  std::vector<FeatureMatch> f;
  int i = 0;
  for (const auto& p_kf : groundPoints(40)) {
    Eigen::Vector2d p_cur = truth.inverse() * p_kf;
    if (i++ % 5 == 0) p_cur += Eigen::Vector2d(0.8, -0.6);  // 20 % wrong matches
    f.push_back({p_kf, p_cur});
  }
  SE2 T(0.25, 0.0, 0.0);
  ASSERT_TRUE(solveRelativePose(f, {}, PoseSolverParams{}, &T));
  EXPECT_NEAR(T.x(), truth.x(), 0.01);
  EXPECT_NEAR(T.theta(), truth.theta(), 0.005);
}

// A prior joins the measurements as information: a strong one holds the solution at its pose, a
// weak one leaves the measurements' solution, and one of the same information as the features
// (here: along x only) lands half way along that axis.
TEST(PoseSolverTest, APriorWeighsAsItsInformationSays) {
  const SE2 truth(0.3, 0.0, 0.05);
  std::vector<FeatureMatch> f;
  for (const auto& p_kf : groundPoints(40)) f.push_back({p_kf, truth.inverse() * p_kf});
  PosePrior prior;
  prior.T = SE2(0.31, 0.0, 0.05);  // 1 cm off: well inside the features' Cauchy scale
  const auto solve = [&](const Eigen::Matrix3d& sqrt_info) {
    prior.sqrt_information = sqrt_info;
    SE2 T(0.25, 0.0, 0.0);
    EXPECT_TRUE(solveRelativePose(f, {}, PoseSolverParams{}, &T, nullptr, &prior));
    return T;
  };
  EXPECT_NEAR(solve(1e4 * Eigen::Matrix3d::Identity()).x(), 0.31, 1e-4);
  EXPECT_NEAR(solve(1e-4 * Eigen::Matrix3d::Identity()).x(), 0.3, 1e-6);
  // 40 points, each x residual of weight 1: the information on x is 40 (sqrt 40 for the prior).
  Eigen::Matrix3d half = Eigen::Matrix3d::Zero();
  half(0, 0) = std::sqrt(40.0);
  EXPECT_NEAR(solve(half).x(), 0.305, 3e-4);
}

TEST(PoseSolverTest, NothingToSolve) {
  SE2 T(1, 2, 0.3);
  EXPECT_FALSE(solveRelativePose({}, {}, PoseSolverParams{}, &T));
  EXPECT_EQ(T.x(), 1.0);
}

TEST(LocalBundleAdjustmentTest, RefinesPosesAndPointsToTheTruth) {
  const std::vector<Eigen::Vector2d> pts = groundPoints(25);
  const std::vector<SE2> truth = {SE2(0.3, 0.02, 0.03), SE2(0.6, 0.05, 0.07), SE2(0.9, 0.1, 0.1)};
  LocalBaProblem p;
  // The keyframe sees its points with an error that the other frames correct.
  for (size_t i = 0; i < pts.size(); ++i)
    p.points.push_back(pts[i] + Eigen::Vector2d(i % 2 ? 0.01 : -0.01, i % 3 ? 0.01 : -0.01));
  for (size_t k = 0; k < truth.size(); ++k) {
    BaFrame f;
    f.T_kf_frame = truth[k] * SE2(0.03, -0.02, 0.01);  // a perturbed tracking estimate
    for (size_t i = 0; i < pts.size(); ++i) f.features.push_back({static_cast<int>(i), truth[k].inverse() * pts[i]});
    p.frames.push_back(f);
  }
  const LocalBaSummary s = solveLocalBundleAdjustment(&p, PoseSolverParams{});
  ASSERT_TRUE(s.usable);
  EXPECT_LT(s.final_cost, s.initial_cost);
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(p.frames[k].T_kf_frame.x(), truth[k].x(), 0.01) << k;
    EXPECT_NEAR(p.frames[k].T_kf_frame.theta(), truth[k].theta(), 0.003) << k;
  }
}

TEST(KeyframeSelectorTest, ThePapersThresholds) {
  const KeyframeSelector s;
  EXPECT_FALSE(s.needNewKeyframe(SE2(1.4, 0, 0), SE2(1.4, 0, 0), 1.0, true));
  EXPECT_TRUE(s.needNewKeyframe(SE2(1.6, 0, 0), SE2(0, 0, 0), 1.0, true));
  EXPECT_TRUE(s.needNewKeyframe(SE2(0, 0, 0.61), SE2(), 1.0, true));
  EXPECT_TRUE(s.needNewKeyframe(SE2(), SE2(), 3.1, true));
  // Too few measurements: the odometry's distance decides.
  EXPECT_TRUE(s.needNewKeyframe(SE2(), SE2(1.6, 0, 0), 1.0, false));
  EXPECT_FALSE(s.needNewKeyframe(SE2(1.6, 0, 0), SE2(0.2, 0, 0), 1.0, false));
  // A frame with a dead camera waits for a complete one, up to 1.5 times the limits.
  EXPECT_FALSE(s.needNewKeyframe(SE2(1.6, 0, 0), SE2(1.6, 0, 0), 1.0, true, false));
  EXPECT_FALSE(s.needNewKeyframe(SE2(), SE2(), 4.4, true, false));
  EXPECT_TRUE(s.needNewKeyframe(SE2(2.3, 0, 0), SE2(2.3, 0, 0), 1.0, true, false));
  EXPECT_TRUE(s.needNewKeyframe(SE2(0, 0, 0.91), SE2(), 1.0, true, false));
}

}  // namespace
}  // namespace vilivo
