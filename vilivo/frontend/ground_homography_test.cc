#include "vilivo/frontend/ground_homography.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>

#include "vilivo/core/counter_rng.h"
#include "vilivo/core/error.h"
#include "vilivo/core/se3.h"
#include "vilivo/core/warnings.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {
namespace {

constexpr double kDeg = 180.0 / M_PI;

// The undistorted view of a camera: a pinhole with a quarter-width focal length, centred.
Eigen::Matrix3d undistortedK(const CameraModel& m) {
  Eigen::Matrix3d K;
  K << m.width() / 4.0, 0, m.width() / 2.0, 0, m.width() / 4.0, m.height() / 2.0, 0, 0, 1;
  return K;
}

GroundHomographyCalibration calibrationOf(const Rig& rig) {
  GroundHomographyCalibration c;
  c.name = rig.name;
  c.vehicle = rig.vehicle;
  for (const RigCamera& rc : rig.cameras) {
    const Eigen::Matrix3d K = undistortedK(*rc.model);
    c.cameras.push_back({rc.name, rc.model, K, groundHomography(K, rc.T_B_C), {}});
  }
  return c;
}

void expectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol_m,
                    double tol_deg, const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tol_m) << what;
  EXPECT_LT(rotationAngle(a.linear().transpose() * b.linear()) * kDeg, tol_deg) << what;
}

// Homographies made from the sim's cameras (both default rigs) give back their extrinsics: the
// issue asks for 1 mm and 0.01 deg; checked to 1e-9 m and 1e-7 deg.
TEST(GroundHomographyTest, ExactHomographiesGiveBackTheExtrinsics) {
  for (const char* path : {"scenes/rigs/default.yaml", "scenes/rigs/default-640x400.yaml"}) {
    const Rig rig = loadRig(path);
    const Rig back = rigFromGroundHomographies(calibrationOf(rig), "calib.yaml");
    ASSERT_EQ(back.cameras.size(), rig.cameras.size());
    for (size_t i = 0; i < rig.cameras.size(); ++i)
      expectSamePose(back.cameras[i].T_B_C, rig.cameras[i].T_B_C, 1e-9, 1e-7,
                     std::string(path) + " " + rig.cameras[i].name);
  }
}

// As a floor-pattern calibration makes them: H fitted (cv::findHomography, least squares) to
// ground points seen in the fisheye image with 0.1 px of seeded pixel noise, then undistorted.
// Measured: front 1.54 mm / 0.0094 deg (the pattern it sees is the farthest), rear 0.54 mm, left
// 0.32 mm, right 0.11 mm, all under 0.01 deg; bound 3 mm and 0.02 deg. (Exact homographies
// meet the 1 mm / 0.01 deg by twelve orders of magnitude, the test above.)
TEST(GroundHomographyTest, FittedHomographiesGiveBackTheExtrinsics) {
  const Rig rig = loadRig("scenes/rigs/default.yaml");
  for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
    const RigCamera& c = rig.cameras[ci];
    const Eigen::Matrix3d K = undistortedK(*c.model);
    std::vector<cv::Point2d> img, ground;
    int k = 0;
    for (double x = -8; x <= 8; x += 0.25)
      for (double y = -8; y <= 8; y += 0.25) {
        const Eigen::Vector3d p_C = c.T_B_C.inverse() * Eigen::Vector3d(x, y, 0);
        Eigen::Vector2d px;
        if (!c.model->project(p_C, &px) || !c.model->isValidPixel(px)) continue;
        if (p_C.z() < 0.3 * p_C.norm() || p_C.norm() > 6.0) continue;  // a pattern near the car
        CounterRng rng(11, RandomStream::kSensorNoise, 0, ci, k++);
        px += 0.1 * Eigen::Vector2d(rng.normal(), rng.normal());
        Eigen::Vector3d b;
        ASSERT_TRUE(c.model->unproject(px, &b));
        const Eigen::Vector3d u = K * (b / b.z());
        img.emplace_back(u.x(), u.y());
        ground.emplace_back(x, y);
      }
    ASSERT_GT(img.size(), 200u) << c.name;
    const cv::Mat Hcv = cv::findHomography(img, ground, 0);
    Eigen::Matrix3d H;
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) H(r, q) = Hcv.at<double>(r, q);
    const Eigen::Isometry3d T = extrinsicsFromGroundHomography(K, H, "calib.yaml", c.name);
    const double dt = (T.translation() - c.T_B_C.translation()).norm();
    const double dr = rotationAngle(T.linear().transpose() * c.T_B_C.linear()) * kDeg;
    std::printf("%s: %zu points, %.3f mm, %.4f deg\n", c.name.c_str(), img.size(), dt * 1e3, dr);
    EXPECT_LT(dt, 3e-3) << c.name;
    EXPECT_LT(dr, 0.02) << c.name;
  }
}

// The file round trip, and the same surround-view table from either form of the calibration.
TEST(GroundHomographyTest, FileRoundTripBuildsTheSameSurroundView) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  const std::string text = formatGroundHomographyCalibration(calibrationOf(rig));
  const Rig back =
      rigFromGroundHomographies(parseGroundHomographyCalibration(text, "calib.yaml"), "calib.yaml");
  EXPECT_EQ(back.vehicle.length, rig.vehicle.length);
  const SurroundView a(rig), b(back);
  double worst = 0.0;
  for (int v = 0; v < 384; v += 7)
    for (int u = 0; u < 384; u += 7) {
      const auto ta = a.taps(u, v), tb = b.taps(u, v);
      ASSERT_EQ(ta.size(), tb.size());
      for (size_t i = 0; i < ta.size(); ++i) {
        EXPECT_EQ(ta[i].camera, tb[i].camera);
        worst = std::max(worst, (ta[i].px - tb[i].px).norm());
      }
    }
  EXPECT_LT(worst, 1e-6);
}

// The rig made from homographies keeps them (and a rig file carries them); a surround view that
// maps the ground through exact homographies has the table of the one through the extrinsics,
// whatever scale the homographies were written in, and one through homographies 2 cm off on the
// ground moves its camera's view by those 2 cm.
TEST(GroundHomographyTest, SurroundViewFromTheHomographies) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  GroundHomographyCalibration calib = calibrationOf(rig);
  calib.cameras[1].H_ground_from_undistorted *= -3.5;  // a homography is defined up to scale and sign
  const Rig from_h = rigFromGroundHomographies(calib, "calib.yaml");
  for (const RigCamera& c : from_h.cameras) ASSERT_TRUE(c.ground_homography) << c.name;
  const Rig back = parseRig(formatRig(from_h), "rig.yaml");
  for (size_t i = 0; i < back.cameras.size(); ++i) {
    ASSERT_TRUE(back.cameras[i].ground_homography);
    EXPECT_LT((back.cameras[i].ground_homography->H_ground_from_undistorted -
               from_h.cameras[i].ground_homography->H_ground_from_undistorted).norm(), 1e-9);
    EXPECT_LT((back.cameras[i].ground_homography->K_u - from_h.cameras[i].ground_homography->K_u).norm(), 1e-9);
  }
  SurroundViewOptions by_h;
  by_h.ground_mapping = GroundMapping::kHomography;
  const SurroundView a(rig), b(back, by_h);
  double worst = 0.0;
  size_t compared = 0;
  for (int v = 0; v < 384; v += 5)
    for (int u = 0; u < 384; u += 5) {
      const auto ta = a.views(u, v), tb = b.views(u, v);
      ASSERT_EQ(ta.size(), tb.size()) << u << "," << v;
      for (size_t i = 0; i < ta.size(); ++i) {
        EXPECT_EQ(ta[i].camera, tb[i].camera);
        worst = std::max(worst, (ta[i].px - tb[i].px).norm());
        ++compared;
      }
    }
  EXPECT_GT(compared, 4000u);
  EXPECT_LT(worst, 1e-6);

  // The front camera's homography moved 2 cm along x on the ground.
  Rig shifted = back;
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 2) = 0.02;
  shifted.cameras[0].ground_homography->H_ground_from_undistorted =
      S * shifted.cameras[0].ground_homography->H_ground_from_undistorted;
  const SurroundView c(shifted, by_h);
  // Ground point g now takes the front pixel that sees g - 2 cm along x.
  size_t checked = 0;
  for (int v = 0; v < 384; v += 7)
    for (int u = 0; u < 384; u += 7)
      for (const auto& t : c.views(u, v)) {
        if (t.camera != 0) continue;
        const Eigen::Vector2d g = c.grid().pixelToBase(Eigen::Vector2d(u, v));
        Eigen::Vector2d px;
        ASSERT_TRUE(rig.cameras[0].model->project(rig.cameras[0].T_B_C.inverse() * Eigen::Vector3d(g.x() - 0.02, g.y(), 0.0), &px));
        EXPECT_LT((px - t.px).norm(), 1e-6) << u << "," << v;
        ++checked;
      }
  EXPECT_GT(checked, 300u);
}

std::string expectError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(GroundHomographyTest, BadHomographiesAreInputErrors) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  const RigCamera& front = *rig.find("front");
  const Eigen::Matrix3d K = undistortedK(*front.model);
  const Eigen::Matrix3d H = groundHomography(K, front.T_B_C);
  // Singular.
  Eigen::Matrix3d S = H;
  S.row(2) = S.row(0);
  std::string e = expectError([&] { extrinsicsFromGroundHomography(K, S, "calib.yaml", "front"); });
  EXPECT_TRUE(has(e, "calib.yaml") && has(e, "cameras[front]") && has(e, "invertible")) << e;
  // A homography that does not map the ground plane: sheared and stretched far beyond any
  // calibration's error (a few % is fitted, HomographiesOffOrthogonalAreFittedWithTheirResidual).
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 1) = 0.6;
  shear(1, 1) = 1.8;
  Eigen::Matrix3d D = H * shear;
  e = expectError([&] { extrinsicsFromGroundHomography(K, D, "calib.yaml", "front"); });
  EXPECT_TRUE(has(e, "cameras[front].H_ground_from_undistorted") && has(e, "ground plane")) << e;
  // Not finite.
  Eigen::Matrix3d N = H;
  N(1, 1) = std::nan("");
  e = expectError([&] { extrinsicsFromGroundHomography(K, N, "calib.yaml", "front"); });
  EXPECT_TRUE(has(e, "finite")) << e;
  // A camera 20 m up.
  Eigen::Isometry3d high = front.T_B_C;
  high.translation().z() = 20.0;
  e = expectError([&] {
    extrinsicsFromGroundHomography(K, groundHomography(K, high), "calib.yaml", "front");
  });
  EXPECT_TRUE(has(e, "10 m")) << e;
}

// Homographies off orthogonal by a few % (a workshop calibration's: issue 22 measured norm ratios
// 0.96-1.015 and cosines up to 0.03) are fitted, not refused: the nearest pose, with its ground
// residual, and a warning above kGroundFitWarnM. The exact homography's fit has no residual.
TEST(GroundHomographyTest, HomographiesOffOrthogonalAreFittedWithTheirResidual) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  for (const RigCamera& c : rig.cameras) {
    const Eigen::Matrix3d K = undistortedK(*c.model);
    const Eigen::Matrix3d H = groundHomography(K, c.T_B_C);
    const GroundPoseFit exact = fitExtrinsicsToGroundHomography(*c.model, K, H, "calib.yaml", c.name);
    expectSamePose(exact.T_B_C, c.T_B_C, 1e-9, 1e-7, c.name);
    EXPECT_LT(exact.ground_rms_m, 1e-9) << c.name;
    EXPECT_GT(exact.points, 200u) << c.name;
    // 3 % along one undistorted axis and a 2 % shear.
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    A(1, 1) = 1.03;
    A(0, 1) = 0.02;
    const GroundPoseFit off = fitExtrinsicsToGroundHomography(*c.model, K, H * A, "calib.yaml", c.name);
    const double dt = (off.T_B_C.translation() - c.T_B_C.translation()).norm();
    const double dr = rotationAngle(off.T_B_C.linear().transpose() * c.T_B_C.linear()) * kDeg;
    std::printf("%s: ratio %.4f cosine %.4f: %zu points, ground %.2f cm RMS (max %.2f), image %.2f px, pose %.1f mm %.3f deg\n",
                c.name.c_str(), off.norm_ratio, off.cosine, off.points, 100 * off.ground_rms_m, 100 * off.ground_max_m,
                off.image_rms_px, dt * 1e3, dr);
    EXPECT_GT(std::abs(off.norm_ratio - 1.0) + std::abs(off.cosine), 0.01) << c.name;
    EXPECT_GT(off.ground_rms_m, 1e-3) << c.name;
    EXPECT_LT(off.ground_rms_m, kGroundFitMaxM) << c.name;
    EXPECT_LT(dt, 0.1) << c.name;
    EXPECT_LT(dr, 3.0) << c.name;
  }
  // Through a calibration: one warning per camera whose residual is above the bound, naming it.
  GroundHomographyCalibration calib = calibrationOf(rig);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(1, 1) = 1.05;
  for (GroundHomographyCamera& c : calib.cameras) c.H_ground_from_undistorted = c.H_ground_from_undistorted * A;
  std::vector<std::string> warnings;
  std::vector<GroundPoseFit> fits;
  const auto previous = setWarningSink([&](const std::string& w) { warnings.push_back(w); });
  rigFromGroundHomographies(calib, "calib.yaml", &fits);
  setWarningSink(previous);
  ASSERT_EQ(fits.size(), calib.cameras.size());
  size_t above = 0;
  for (const GroundPoseFit& f : fits) above += f.ground_rms_m > kGroundFitWarnM;
  EXPECT_EQ(warnings.size(), above);
  for (const std::string& w : warnings) EXPECT_TRUE(has(w, "calib.yaml") && has(w, "cm RMS")) << w;
}

TEST(GroundHomographyTest, CalibrationWithoutACameraIsAnInputError) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  GroundHomographyCalibration c = calibrationOf(rig);
  c.cameras.erase(c.cameras.begin() + 1);  // rear
  const std::string e = expectError([&] { rigFromGroundHomographies(c, "calib.yaml"); });
  EXPECT_TRUE(has(e, "calib.yaml") && has(e, "'rear'")) << e;
}

TEST(GroundHomographyTest, MalformedFilesAreInputErrors) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  const std::string good = formatGroundHomographyCalibration(calibrationOf(rig));
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  };
  std::string e = expectError([&] {
    parseGroundHomographyCalibration(replaced("undistorted: {fx:", "undistorted: {fxx:"), "c.yaml");
  });
  EXPECT_TRUE(has(e, "c.yaml:") && has(e, "cameras[front].undistorted.fxx")) << e;
  e = expectError([&] {
    parseGroundHomographyCalibration(replaced("H_ground_from_undistorted:\n      - [",
                                              "H_ground_from_undistorted:\n      - [.nan, "),
                                     "c.yaml");
  });
  EXPECT_TRUE(has(e, "cameras[front].H_ground_from_undistorted")) << e;
  e = expectError([&] { parseGroundHomographyCalibration("cameras: [", "c.yaml"); });
  EXPECT_TRUE(has(e, "YAML")) << e;
}

}  // namespace
}  // namespace vilivo
