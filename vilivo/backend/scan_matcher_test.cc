#include "vilivo/backend/scan_matcher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vilivo/backend/synthetic_scan.h"

namespace vilivo {
namespace {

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

}  // namespace
}  // namespace vilivo
