#include "vilivo/core/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "vilivo/core/camera_factory.h"
#include "vilivo/core/double_sphere.h"
#include "vilivo/core/error.h"
#include "vilivo/core/kannala_brandt.h"
#include "vilivo/core/pinhole.h"
#include "vilivo/core/radial_poly.h"

namespace vilivo {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A representative lens of each model.
template <typename M>
M makeModel();

template <>
Pinhole makeModel<Pinhole>() {
  return Pinhole(640, 480, 120.0, {320.0, 318.0, 319.5, 239.5});
}
template <>
KannalaBrandt makeModel<KannalaBrandt>() {
  return KannalaBrandt(640, 400, 190.0, {180.0, 181.0, 318.7, 201.3, 0.05, -0.01, 0.002, -0.0002});
}
template <>
RadialPoly makeModel<RadialPoly>() {
  // WoodScape's real front camera.
  return RadialPoly(1280, 966, 190.0, {339.749, -31.988, 48.275, -7.201, 3.942, -3.093, 1.0});
}
template <>
DoubleSphere makeModel<DoubleSphere>() {
  return DoubleSphere(640, 480, 190.0, {156.0, 155.0, 319.5, 239.5, -0.18, 0.59});
}

Eigen::Vector3d direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

template <typename M>
class CameraModelTest : public ::testing::Test {
 protected:
  M cam = makeModel<M>();
};

using Models = ::testing::Types<Pinhole, KannalaBrandt, RadialPoly, DoubleSphere>;
TYPED_TEST_SUITE(CameraModelTest, Models);

TYPED_TEST(CameraModelTest, IsValidOverItsFieldOfView) { EXPECT_EQ(this->cam.validate(), ""); }

// project(unproject(px)) == px over the whole valid image.
TYPED_TEST(CameraModelTest, PixelRoundTripOverWholeImage) {
  const CameraModel& cam = this->cam;
  int valid = 0;
  double worst = 0.0;
  for (double v = -0.5; v < cam.height() - 0.5; v += 3.7) {
    for (double u = -0.5; u < cam.width() - 0.5; u += 3.7) {
      const Eigen::Vector2d px(u, v);
      Eigen::Vector3d b;
      if (!cam.unproject(px, &b)) continue;
      ++valid;
      EXPECT_NEAR(b.norm(), 1.0, 1e-12);
      Eigen::Vector2d back;
      ASSERT_TRUE(cam.project(b, &back)) << "pixel " << px.transpose();
      worst = std::max(worst, (back - px).norm());
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_LT(worst, 1e-6);
}

// unproject(project(b)) == b for directions up to the edge of the field of view (95 degrees
// off axis for the 190 degree lenses), all around the axis.
TYPED_TEST(CameraModelTest, BearingRoundTripToTheEdgeOfTheFieldOfView) {
  const CameraModel& cam = this->cam;
  for (int i = 0; i <= 200; ++i) {
    const double theta = cam.maxTheta() * i / 200.0;
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d d = direction(theta, j * 15.0 * kDeg + 0.1);
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.project(3.5 * d, &px)) << "theta " << theta / kDeg;
      Eigen::Vector3d b;
      ASSERT_TRUE(cam.unproject(px, &b)) << "theta " << theta / kDeg;
      EXPECT_LT((b - d).norm(), 1e-9) << "theta " << theta / kDeg;
    }
  }
}

TYPED_TEST(CameraModelTest, RejectsDirectionsBeyondTheFieldOfView) {
  const CameraModel& cam = this->cam;
  Eigen::Vector2d px;
  for (int j = 0; j < 8; ++j) {
    EXPECT_FALSE(cam.project(direction(cam.maxTheta() + 0.5 * kDeg, j * 45.0 * kDeg), &px));
    EXPECT_TRUE(cam.project(direction(cam.maxTheta() - 0.5 * kDeg, j * 45.0 * kDeg), &px));
  }
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0, 0, -1), &px));
  EXPECT_FALSE(cam.project(Eigen::Vector3d::Zero(), &px));
  Eigen::Vector3d b;
  EXPECT_FALSE(cam.isValidPixel(Eigen::Vector2d(-1.0, 10.0)));
  EXPECT_FALSE(cam.unproject(Eigen::Vector2d(1e7, 1e7), &b));
}

TYPED_TEST(CameraModelTest, ProjectionIgnoresTheDistanceAlongTheRay) {
  const CameraModel& cam = this->cam;
  const Eigen::Vector3d d = direction(0.4 * cam.maxTheta(), 1.0);
  Eigen::Vector2d a, b;
  ASSERT_TRUE(cam.project(d, &a));
  ASSERT_TRUE(cam.project(123.0 * d, &b));
  EXPECT_LT((a - b).norm(), 1e-9);
}

Eigen::Matrix<double, 2, 3> numericProjectJacobian(const CameraModel& cam, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  const double h = 1e-6 * std::max(1.0, p.norm());
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp[k] = h;
    Eigen::Vector2d a, b;
    EXPECT_TRUE(cam.project(p + dp, &a));
    EXPECT_TRUE(cam.project(p - dp, &b));
    J.col(k) = (a - b) / (2.0 * h);
  }
  return J;
}

TYPED_TEST(CameraModelTest, ProjectJacobianMatchesNumeric) {
  const CameraModel& cam = this->cam;
  // On the axis too: the radial models must stay exact where x / r is undefined.
  const std::vector<double> thetas = {0.0, 1e-7, 0.1, 0.5, 0.8 * cam.maxTheta(),
                                      cam.maxTheta() - 1e-4};
  for (double theta : thetas) {
    for (double phi : {0.3, 2.0, 4.1}) {
      const Eigen::Vector3d p = 2.7 * direction(theta, phi);
      Eigen::Vector2d px;
      CameraModel::Jacobian23 J;
      ASSERT_TRUE(cam.project(p, &px, &J));
      const Eigen::Matrix<double, 2, 3> Jn = numericProjectJacobian(cam, p);
      EXPECT_LT((J - Jn).norm(), 1e-5 * std::max(1.0, Jn.norm()))
          << "theta " << theta / kDeg << "\nanalytic\n" << J << "\nnumeric\n" << Jn;
    }
  }
}

TYPED_TEST(CameraModelTest, UnprojectJacobianMatchesNumeric) {
  const CameraModel& cam = this->cam;
  for (double theta : {0.0, 0.2, 0.7, 0.9 * cam.maxTheta()}) {
    for (double phi : {0.5, 2.5, 5.0}) {
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.project(direction(theta, phi), &px));
      Eigen::Vector3d b;
      CameraModel::Jacobian32 J;
      ASSERT_TRUE(cam.unproject(px, &b, &J));
      Eigen::Matrix<double, 3, 2> Jn;
      const double h = 1e-4;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d d = Eigen::Vector2d::Zero();
        d[k] = h;
        Eigen::Vector3d a, c;
        ASSERT_TRUE(cam.unproject(px + d, &a));
        ASSERT_TRUE(cam.unproject(px - d, &c));
        Jn.col(k) = (a - c) / (2.0 * h);
      }
      EXPECT_LT((J - Jn).norm(), 1e-6 * std::max(1.0, Jn.norm()) + 1e-9)
          << "theta " << theta / kDeg << "\nanalytic\n" << J << "\nnumeric\n" << Jn;
      EXPECT_LT((b.transpose() * J).norm(), 1e-12);  // tangent to the unit sphere
    }
  }
}

TYPED_TEST(CameraModelTest, ScaledModelScalesPixels) {
  const CameraModel& cam = this->cam;
  const std::unique_ptr<CameraModel> half = cam.scaled(0.5);
  EXPECT_EQ(half->width(), (cam.width() + 1) / 2);
  for (double theta : {0.0, 0.3, 0.9 * cam.maxTheta()}) {
    const Eigen::Vector3d d = direction(theta, 0.7);
    Eigen::Vector2d a, b;
    ASSERT_TRUE(cam.project(d, &a));
    ASSERT_TRUE(half->project(d, &b));
    EXPECT_LT(((a.array() + 0.5) * 0.5 - 0.5 - b.array()).matrix().norm(), 1e-9);
  }
}

TYPED_TEST(CameraModelTest, FactoryRebuildsTheSameModel) {
  const CameraModel& cam = this->cam;
  const CameraParams p = cam.params();
  const std::map<std::string, double> k(p.begin(), p.end());
  const auto rebuilt =
      makeCameraModel(cam.modelName(), cam.width(), cam.height(), cam.fovDeg(), k, "test", "");
  const Eigen::Vector3d d = direction(0.6 * cam.maxTheta(), 2.2);
  Eigen::Vector2d a, b;
  ASSERT_TRUE(cam.project(d, &a));
  ASSERT_TRUE(rebuilt->project(d, &b));
  EXPECT_EQ(a, b);
}

// Kannala-Brandt equals OpenCV's cv::fisheye where both are valid (below 80 degrees off axis).
TEST(KannalaBrandtTest, MatchesOpenCvFisheyeBelow80Degrees) {
  const KannalaBrandt cam = makeModel<KannalaBrandt>();
  const auto& k = cam.intrinsics();
  std::vector<cv::Point3d> points;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j < 12; ++j) {
      const Eigen::Vector3d d = 4.0 * direction(i * kDeg, j * 30.0 * kDeg + 0.2);
      points.emplace_back(d.x(), d.y(), d.z());
    }
  std::vector<cv::Point2d> cv_px;
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const cv::Vec4d D(k.k1, k.k2, k.k3, k.k4);
  cv::fisheye::projectPoints(points, cv_px, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project({points[i].x, points[i].y, points[i].z}, &px));
    EXPECT_NEAR(px.x(), cv_px[i].x, 1e-6);
    EXPECT_NEAR(px.y(), cv_px[i].y, 1e-6);
  }
}

// WoodScape's front camera against values computed by hand from the readme's formula:
// theta = atan2(chi, Z), rho = k1 theta + k2 theta^2 + k3 theta^3 + k4 theta^4,
// u = rho X / chi + cx_offset + 640 - 0.5, v = rho Y / chi + cy_offset + 483 - 0.5.
TEST(RadialPolyTest, WoodScapeFrontCameraByHand) {
  const RadialPoly cam = makeModel<RadialPoly>();
  struct Case {
    Eigen::Vector3d p;
    double u, v;
  };
  const Case cases[] = {
      // theta = pi/4, rho = 267.754360433
      {{1, 0, 1}, 911.196360433, 479.407000000},
      {{0, 1, 1}, 643.442000000, 747.161360433},
      // theta = 0.640522312679, rho = 215.967070397
      {{1, -2, 3}, 740.025410062, 286.240179877},
      // theta = pi/2, rho = 598.012576646
      {{1, 0, 0}, 1241.454576646, 479.407000000},
      // behind the image plane: theta = 1.606558161257 (92 degrees), rho = 615.469416830
      {{2, 1, -0.08}, 1193.934581642, 754.653290821},
      // on the axis: the principal point
      {{0, 0, 5}, 643.442, 479.407},
  };
  for (const Case& c : cases) {
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project(c.p, &px));
    EXPECT_NEAR(px.x(), c.u, 1e-6) << c.p.transpose();
    EXPECT_NEAR(px.y(), c.v, 1e-6) << c.p.transpose();
  }
}

TEST(CameraFactoryTest, RejectsBadModels) {
  const std::map<std::string, double> kb = {{"fx", 200}, {"fy", 200}, {"cx", 320}, {"cy", 200},
                                            {"k1", 0.0}, {"k2", 0.0}, {"k3", 0.0}, {"k4", 0.0}};
  EXPECT_NO_THROW(makeCameraModel("kannala_brandt", 640, 400, 190.0, kb, "rig.yaml", "cameras[f]."));
  EXPECT_THROW(makeCameraModel("fisheye62", 640, 400, 190.0, kb, "rig.yaml", ""), InputError);
  auto missing = kb;
  missing.erase("k3");
  try {
    makeCameraModel("kannala_brandt", 640, 400, 190.0, missing, "rig.yaml:7", "cameras[front].");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "rig.yaml:7");
    EXPECT_EQ(e.field(), "cameras[front].intrinsics.k3");
  }
  auto unknown = kb;
  unknown["k5"] = 0.0;
  EXPECT_THROW(makeCameraModel("kannala_brandt", 640, 400, 190.0, unknown, "r", ""), InputError);
  auto nan = kb;
  nan["fx"] = std::nan("");
  EXPECT_THROW(makeCameraModel("kannala_brandt", 640, 400, 190.0, nan, "r", ""), InputError);
  // A lens that folds back before 95 degrees: theta_d = theta (1 - 0.5 theta^2) peaks at 46.8 deg.
  auto folding = kb;
  folding["k1"] = -0.5;
  try {
    makeCameraModel("kannala_brandt", 640, 400, 190.0, folding, "r", "cameras[front].");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("monotonic"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(makeCameraModel("kannala_brandt", 640, 400, 90.0, folding, "r", ""));
  EXPECT_THROW(makeCameraModel("pinhole", 640, 400, 190.0, {{"fx", 1}, {"fy", 1}, {"cx", 1}, {"cy", 1}}, "r", ""),
               InputError);
  EXPECT_THROW(makeCameraModel("kannala_brandt", 0, 400, 190.0, kb, "r", ""), InputError);
}

}  // namespace
}  // namespace vilivo
