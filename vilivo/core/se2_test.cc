#include "vilivo/core/se2.h"

#include <gtest/gtest.h>

#include "vilivo/core/se3.h"

namespace vilivo {
namespace {

TEST(SE2Test, ComposeAndInverse) {
  const SE2 a(1.0, 2.0, 0.5), b(-0.3, 0.7, -2.0);
  const SE2 ab = a * b;
  const Eigen::Vector2d p(0.4, -1.1);
  EXPECT_LT(((ab * p) - (a * (b * p))).norm(), 1e-12);
  const SE2 id = a * a.inverse();
  EXPECT_NEAR(id.x(), 0.0, 1e-12);
  EXPECT_NEAR(id.y(), 0.0, 1e-12);
  EXPECT_NEAR(id.theta(), 0.0, 1e-12);
}

TEST(SE2Test, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25 - 4.0 * M_PI), 0.25, 1e-12);
}

// Driving an arc of radius R by the distance s ends at (R sin(s/R), R (1 - cos(s/R))).
TEST(SE2Test, ExpIsExactOnArcs) {
  for (double R : {2.0, -5.0, 40.0}) {
    for (double s : {0.1, 3.0, 12.0}) {
      const SE2 T = SE2::exp({s, 0.0, s / R});
      EXPECT_NEAR(T.x(), R * std::sin(s / R), 1e-12);
      EXPECT_NEAR(T.y(), R * (1.0 - std::cos(s / R)), 1e-12);
      EXPECT_NEAR(T.theta(), wrapAngle(s / R), 1e-12);
    }
  }
  const SE2 straight = SE2::exp({2.5, 0.0, 0.0});
  EXPECT_NEAR(straight.x(), 2.5, 1e-15);
}

TEST(SE2Test, LogInvertsExp) {
  for (const Eigen::Vector3d& xi : {Eigen::Vector3d(1.0, 0.2, 0.3), Eigen::Vector3d(-2.0, 1.0, -3.0),
                                   Eigen::Vector3d(0.5, 0.0, 1e-12)}) {
    EXPECT_LT((SE2::exp(xi).log() - xi).norm(), 1e-12) << xi.transpose();
  }
}

TEST(SE2Test, IsometryRoundTrip) {
  const SE2 a(3.0, -1.0, 2.9);
  const SE2 b = SE2::fromIsometry(a.toIsometry());
  EXPECT_NEAR(b.x(), 3.0, 1e-12);
  EXPECT_NEAR(b.theta(), 2.9, 1e-12);
}

TEST(SE3Test, LookDirectionIsARotationWithTheAxisWhereAsked) {
  const Eigen::Matrix3d R = lookDirection(0.5, 0.3, 0.2);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d z = R.col(2);
  EXPECT_NEAR(std::atan2(z.y(), z.x()), 0.5, 1e-12);
  EXPECT_NEAR(std::asin(-z.z()), 0.3, 1e-12);
  // Without roll, image x is horizontal and image y points down.
  const Eigen::Matrix3d R0 = lookDirection(1.0, 0.4);
  EXPECT_NEAR(R0.col(0).z(), 0.0, 1e-15);
  EXPECT_LT(R0.col(1).z(), 0.0);
}

}  // namespace
}  // namespace vilivo
