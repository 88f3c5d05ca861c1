#include "vilivo/backend/scan_matcher.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "vilivo/backend/synthetic_scan.h"

namespace vilivo {
namespace {

using testing::corridorScan;
using testing::roomScan;

TEST(PointToLineSolveTest, RecoversAKnownMotionExactly) {
  const SE2 truth(0.3, -0.2, 0.15);
  std::vector<Eigen::Vector2d> p, q, n;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d pi(std::cos(i * 0.7) * (2 + i * 0.1), std::sin(i * 1.3) * 3);
    const Eigen::Vector2d ni = Eigen::Rotation2Dd(i * 0.9).toRotationMatrix() * Eigen::Vector2d::UnitX();
    const Eigen::Vector2d tangent(-ni.y(), ni.x());
    p.push_back(pi);
    q.push_back(truth * pi + (0.37 * i - 2.0) * tangent);  // anywhere on the line
    n.push_back(ni);
  }
  SE2 T;
  ASSERT_TRUE(solvePointToLine(p, q, n, &T));
  EXPECT_NEAR(T.x(), 0.3, 1e-9);
  EXPECT_NEAR(T.y(), -0.2, 1e-9);
  EXPECT_NEAR(T.theta(), 0.15, 1e-9);
}

TEST(PointToLineSolveTest, RejectsDegenerateGeometry) {
  // All normals parallel: a corridor does not fix the motion along it.
  std::vector<Eigen::Vector2d> p, q, n;
  for (int i = 0; i < 10; ++i) {
    p.emplace_back(i, 1.0);
    q.emplace_back(i, 1.0);
    n.emplace_back(0.0, 1.0);
  }
  SE2 T;
  EXPECT_FALSE(solvePointToLine(p, q, n, &T));
}

TEST(ScanMatcherTest, RecoversAKnownMotion) {
  const SE2 T_W_ref(0.5, 0.3, 0.1);
  for (const SE2& motion : {SE2(0.2, 0.05, 0.02), SE2(-0.4, 0.1, -0.08), SE2(0.6, -0.2, 0.15)}) {
    const LaserScan ref = roomScan(T_W_ref);
    const LaserScan sens = roomScan(T_W_ref * motion);
    const ScanMatcher matcher;
    // Start from no motion: the matcher must find it alone.
    const ScanMatchResult r = matcher.match(ref, sens, SE2());
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.T_ref_sens.x(), motion.x(), 0.01);
    EXPECT_NEAR(r.T_ref_sens.y(), motion.y(), 0.01);
    EXPECT_NEAR(r.T_ref_sens.theta(), motion.theta(), 0.002);
    EXPECT_GT(r.nvalid, 200);
    EXPECT_LT(r.iterations, 100);
    // Correspondences name real rays.
    for (const auto& c : r.correspondences) {
      EXPECT_TRUE(sens.valid[c.sens]);
      EXPECT_TRUE(ref.valid[c.ref1] && ref.valid[c.ref2]);
      EXPECT_EQ(std::abs(c.ref1 - c.ref2), 1);
    }
  }
}

TEST(ScanMatcherTest, NoisyScansStayAccurate) {
  const SE2 T_W_ref(0.0, 0.0, 0.0), motion(0.35, 0.1, 0.05);
  const LaserScan ref = roomScan(T_W_ref, 0.02, 1);
  const LaserScan sens = roomScan(T_W_ref * motion, 0.02, 2);
  const ScanMatchResult r = ScanMatcher().match(ref, sens, SE2(0.3, 0.0, 0.0));
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.T_ref_sens.x(), motion.x(), 0.02);
  EXPECT_NEAR(r.T_ref_sens.y(), motion.y(), 0.02);
  EXPECT_NEAR(r.T_ref_sens.theta(), motion.theta(), 0.005);
}

TEST(ScanMatcherTest, TooFewPointsIsInvalid) {
  LaserScan ref = roomScan(SE2()), sens = roomScan(SE2(0.1, 0, 0));
  for (size_t i = 5; i < sens.size(); ++i) sens.valid[i] = 0;
  EXPECT_FALSE(ScanMatcher().match(ref, sens, SE2()).valid);
}

TEST(ScanMatcherTest, ACorrectionBeyondTheLimitIsInvalid) {
  const LaserScan ref = roomScan(SE2()), sens = roomScan(SE2(0.1, 0, 0));
  ScanMatcherParams p;
  p.max_linear_correction = 0.05;  // the true correction from the guess is 0.3 m
  EXPECT_FALSE(ScanMatcher(p).match(ref, sens, SE2(0.4, 0, 0)).valid);
}

// The covariance of a match in a room is small and positive definite; a corridor's match is
// degenerate (nothing fixes the motion along it) and invalid.
TEST(ScanMatcherTest, ACorridorIsDegenerateARoomIsNot) {
  const SE2 motion(0.3, 0.05, 0.02);
  const ScanMatchResult room = ScanMatcher().match(roomScan(SE2()), roomScan(motion, 0.01, 1), SE2());
  ASSERT_TRUE(room.valid);
  EXPECT_FALSE(room.degenerate);
  EXPECT_GT(room.information_ratio, 0.05);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(room.covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(std::sqrt(room.covariance(0, 0)), 0.005);  // 1 cm range noise on about 300 points
  EXPECT_LT(std::abs(room.T_ref_sens.x() - motion.x()), 5.0 * std::sqrt(room.covariance(0, 0)) + 0.002);

  const ScanMatchResult corridor =
      ScanMatcher().match(corridorScan(SE2()), corridorScan(SE2(0.3, 0.05, 0.0)), SE2(0.25, 0.0, 0.0));
  EXPECT_TRUE(corridor.degenerate);
  EXPECT_FALSE(corridor.valid);
  EXPECT_LT(corridor.information_ratio, 0.01);
}

// With the guess as a prior the corridor's match is valid: across the corridor and in rotation the
// walls fix it, along it the guess does, with the prior's uncertainty.
TEST(ScanMatcherTest, TheGuessPriorFixesWhatTheScansLeaveOpen) {
  ScanMatcherParams p;
  p.guess_sigma = Eigen::Vector3d(0.05, 0.05, 0.01);
  const SE2 guess(0.25, 0.0, 0.0);
  const ScanMatchResult r =
      ScanMatcher(p).match(corridorScan(SE2()), corridorScan(SE2(0.3, 0.05, 0.0)), guess);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.degenerate);  // the scans alone are
  EXPECT_NEAR(r.T_ref_sens.x(), guess.x(), 0.01);  // along: the guess
  EXPECT_NEAR(r.T_ref_sens.y(), 0.05, 0.002);       // across: the walls
  EXPECT_NEAR(r.T_ref_sens.theta(), 0.0, 0.002);
  EXPECT_GT(r.covariance(0, 0), 10.0 * r.covariance(1, 1));

  // In a room the prior changes the answer by little: the scans know better.
  const SE2 motion(0.3, 0.05, 0.02);
  const ScanMatchResult free = ScanMatcher().match(roomScan(SE2()), roomScan(motion), SE2());
  const ScanMatchResult held = ScanMatcher(p).match(roomScan(SE2()), roomScan(motion), SE2());
  ASSERT_TRUE(free.valid && held.valid);
  EXPECT_LT((held.T_ref_sens.translation() - free.T_ref_sens.translation()).norm(), 0.005);
}

}  // namespace
}  // namespace vilivo
