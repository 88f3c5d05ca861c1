#include "vilivo/backend/scan_matcher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vilivo/core/counter_rng.h"

namespace vilivo {
namespace {

// The scan of a room seen from `T_W_S` (the scan frame in the world): walls of a 14 m x 10 m
// room, a pillar and a parked car, one ray a degree, the nearest hit kept; rays beyond 7.6 m
// (the surround view's reach) are invalid.
LaserScan roomScan(const SE2& T_W_S, double noise = 0.0, uint64_t seed = 0) {
  struct Segment {
    Eigen::Vector2d a, b;
  };
  std::vector<Segment> segs = {
      {{-6, -4}, {8, -4}}, {{8, -4}, {8, 6}}, {{8, 6}, {-6, 6}}, {{-6, 6}, {-6, -4}},
      // a pillar
      {{2, 1}, {2.6, 1}}, {{2.6, 1}, {2.6, 1.6}}, {{2.6, 1.6}, {2, 1.6}}, {{2, 1.6}, {2, 1}},
      // a car
      {{-3, -2.5}, {-1, -2.5}}, {{-1, -2.5}, {-1, -0.7}}, {{-1, -0.7}, {-3, -0.7}}, {{-3, -0.7}, {-3, -2.5}},
  };
  LaserScan s;
  for (int i = 0; i < 360; ++i) {
    const double th = -M_PI + (i + 0.5) * M_PI / 180.0;
    const Eigen::Vector2d o = T_W_S.translation();
    const Eigen::Vector2d d = T_W_S.rotation() * Eigen::Vector2d(std::cos(th), std::sin(th));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& g : segs) {
      const Eigen::Vector2d e = g.b - g.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d w = g.a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (noise > 0 && std::isfinite(best)) best += noise * CounterRng(seed, RandomStream::kSegmentationNoise, 0, 0, i).normal();
    s.theta.push_back(th);
    const bool ok = best < 7.6;
    s.range.push_back(ok ? best : std::nan(""));
    s.valid.push_back(ok ? 1 : 0);
  }
  return s;
}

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
