// Tests of the perturbation model: mount errors in the vehicle's axes, dropout rates, bursts and
// frozen sources, exposure steps, CAN stamps and wheel slip, each deterministic from its seed.
#include "sim/perturbation/perturbations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>


namespace vilivo::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d sideCamera() {
  // A camera on the left mirror looking left and down: its z axis along +y of B, tilted.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-M_PI / 2 - 0.5, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0, 1.0, 1.0);
  return T;
}

// The heading change from a to b about B's z axis, in (-pi, pi].
double turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::remainder(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()), 2 * M_PI);
}

TEST(CameraMountError, RotatesAboutTheVehicleAxesThroughTheCameraCentre) {
  const Eigen::Isometry3d T_B_C = sideCamera();
  CameraMountError e;
  e.rotation_deg = {0, 0, 2.0};  // yaw
  const Eigen::Isometry3d T_B_Ct = T_B_C * e.T_Ccal_C(T_B_C, 0.0);
  EXPECT_NEAR((T_B_Ct.translation() - T_B_C.translation()).norm(), 0.0, 1e-12);
  // The optical axis turned 2 degrees about the vertical, its elevation unchanged.
  const Eigen::Vector3d a = T_B_C.linear().col(2), b = T_B_Ct.linear().col(2);
  EXPECT_NEAR(turn(a, b), 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(a.z(), b.z(), 1e-12);
  // Offsets are in B; a drift adds its rate times the minutes.
  e.translation_m = {0.01, -0.02, 0.03};
  e.drift_deg_per_min = {0, 0, 0.5};
  const Eigen::Isometry3d T_B_Cd = T_B_C * e.T_Ccal_C(T_B_C, 120.0);
  EXPECT_NEAR((T_B_Cd.translation() - T_B_C.translation() - e.translation_m).norm(), 0.0, 1e-12);
  const Eigen::Vector3d d = T_B_Cd.linear().col(2);
  EXPECT_NEAR(turn(a, d), 3.0 * kDeg, 1e-12);
  // No error: the identity.
  EXPECT_TRUE(CameraMountError().T_Ccal_C(T_B_C, 5.0).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(Perturbations, DropoutsHaveTheirRateKindsBurstsAndCameras) {
  Perturbations p;
  p.seed = 11;
  p.dropouts.rate = 0.1;
  p.dropouts.burst_frames = 5;
  const size_t frames = 50000;
  std::map<CameraFault, int> count;
  for (size_t f = 0; f < frames; ++f) {
    const CameraFault k = p.cameraFault(f, 2, "left");
    ++count[k];
    // A burst is one fault (a frozen one in the first burst is black).
    if (f % 5 != 0) {
      EXPECT_EQ(k, p.cameraFault(f - f % 5, 2, "left")) << f;
    }
    if (k == CameraFault::kFrozen) {
      const size_t src = p.frozenSource(f, 2, "left");
      ASSERT_LT(src, f - f % 5);
      EXPECT_EQ(p.cameraFault(src, 2, "left"), CameraFault::kNone);
      EXPECT_EQ(src % 5, 4u);  // the last frame of a good burst
    }
  }
  const double share = 1.0 - static_cast<double>(count[CameraFault::kNone]) / frames;
  const double sigma = std::sqrt(0.1 * 0.9 / (frames / 5.0));  // bursts are the draws
  EXPECT_NEAR(share, 0.1, 4 * sigma);
  for (CameraFault k : {CameraFault::kMissing, CameraFault::kFrozen, CameraFault::kBlack})
    EXPECT_NEAR(count[k] / (share * frames), 1.0 / 3.0, 0.05) << cameraFaultName(k);
  // Deterministic, and another seed or camera draws otherwise.
  int same_seed = 0, other_seed = 0, other_camera = 0;
  Perturbations q = p;
  q.seed = 12;
  for (size_t f = 0; f < 5000; f += 5) {
    same_seed += p.cameraFault(f, 2, "left") == p.cameraFault(f, 2, "left");
    other_seed += p.cameraFault(f, 2, "left") != q.cameraFault(f, 2, "left");
    other_camera += p.cameraFault(f, 2, "left") != p.cameraFault(f, 1, "right");
  }
  EXPECT_EQ(same_seed, 1000);
  EXPECT_GT(other_seed, 100);
  EXPECT_GT(other_camera, 100);
  // Only the listed cameras fail; one kind only when only one is listed.
  p.dropouts.cameras = {"front"};
  p.dropouts.kinds = {CameraFault::kMissing};
  int front = 0;
  for (size_t f = 0; f < 5000; ++f) {
    EXPECT_EQ(p.cameraFault(f, 2, "left"), CameraFault::kNone);
    const CameraFault k = p.cameraFault(f, 0, "front");
    EXPECT_TRUE(k == CameraFault::kNone || k == CameraFault::kMissing);
    front += k == CameraFault::kMissing;
  }
  EXPECT_GT(front, 300);
  // No rate, no faults.
  EXPECT_EQ(Perturbations().cameraFault(3, 0, "front"), CameraFault::kNone);
}

TEST(Perturbations, AFrozenFaultInTheFirstBurstIsBlack) {
  Perturbations p;
  p.dropouts.rate = 1.0;
  p.dropouts.kinds = {CameraFault::kFrozen};
  for (size_t f = 0; f < 20; ++f) EXPECT_EQ(p.cameraFault(f, 0, "front"), CameraFault::kBlack) << f;
}

TEST(Perturbations, ExposureStepsHoldWithinAPeriodAndStayInRange) {
  Perturbations p;
  p.seed = 3;
  p.exposure_steps = {2.0, 1.0};
  Rig rig;
  for (const char* name : {"front", "left"}) {
    RigCamera c;
    c.name = name;
    rig.cameras.push_back(c);
  }
  int changes = 0;
  float last = 0.0f;
  for (double t = 0; t < 100; t += 0.04) {
    const std::vector<CameraConditions> c = p.cameraConditions(rig, t);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_GE(c[0].exposure_gain, 0.5f);
    EXPECT_LE(c[0].exposure_gain, 2.0f);
    EXPECT_TRUE(c[0].T_Ccal_C.isApprox(Eigen::Isometry3d::Identity()));
    if (last != 0.0f && c[0].exposure_gain != last) ++changes;
    last = c[0].exposure_gain;
  }
  EXPECT_GE(changes, 45);  // about one step every 2 s
  EXPECT_LE(changes, 51);
  // The cameras step at their own phases.
  int differ = 0;
  for (double t = 0; t < 100; t += 0.5) differ += p.cameraConditions(rig, t)[0].exposure_gain != p.cameraConditions(rig, t)[1].exposure_gain;
  EXPECT_GT(differ, 150);
  EXPECT_TRUE(Perturbations().cameraConditions(rig, 1.0).empty());
}

TEST(Perturbations, CanStampsAndWheelSlip) {
  Perturbations p;
  p.can = {0.02, 0.001};
  double sum = 0.0, sq = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double t = k / 30.0, e = p.canStamp(t, static_cast<uint64_t>(k)) - t - 0.02;
    EXPECT_LE(std::abs(e), 0.003 + 1e-12);
    sum += e;
    sq += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 5e-5);
  EXPECT_NEAR(std::sqrt(sq / n), 0.001, 5e-5);
  EXPECT_EQ(p.canStamp(1.0, 30), p.canStamp(1.0, 30));
  EXPECT_EQ(Perturbations().canStamp(1.5, 45), 1.5);
  p.wheel_slip = {{10.0, 12.0, 0.1}, {11.0, 13.0, 0.2}};
  EXPECT_EQ(p.wheelSpeedFactor(9.99), 1.0);
  EXPECT_DOUBLE_EQ(p.wheelSpeedFactor(10.5), 1.1);
  EXPECT_DOUBLE_EQ(p.wheelSpeedFactor(11.5), 1.1 * 1.2);
  EXPECT_DOUBLE_EQ(p.wheelSpeedFactor(12.5), 1.2);
  EXPECT_TRUE(p.any());
  EXPECT_FALSE(p.anyCamera());
  EXPECT_FALSE(Perturbations().any());
  EXPECT_NE(p.summary().find("wheel_slip: 20 % from 11 to 13 s"), std::string::npos) << p.summary();
  EXPECT_EQ(p.toJson()["wheel_slip"][1]["slip"], 0.2);
  EXPECT_TRUE(Perturbations().toJson().is_null());
}

}  // namespace
}  // namespace vilivo::sim
