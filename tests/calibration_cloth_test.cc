// A workshop calibration done on rendered images (issue 22): a 40 cm checkerboard cloth on the
// floor around the car, the four fisheye views rendered with the default rig, checker corners found
// in each undistorted image (not taken from the scene), matched to the cloth's corners through a
// rough first guess of the extrinsics (1.5 deg and 5 cm off, as a tape-measured mounting is), a
// homography fitted to them (cv::findHomography, RANSAC), and the project's ground-homography
// calibration made of it. Checked: the fitted extrinsics against the rig's, the squares and seams
// of the surround view built from them (`calib measure`'s check); and the same for homographies
// perturbed as real ones are (a few % off orthogonal). VILIVO_CLOTH_PICTURES=DIR writes the
// undistorted views with their corners and the surround view there.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se3.h"
#include "vilivo/frontend/ground_homography.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/surround_view_check.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

constexpr double kSquare = 0.4;
constexpr double kDeg = 180.0 / M_PI;

// The cloth: a checkerboard of 40 cm squares over 10 x 7.2 m around the car on grey pavement,
// its corners on the world's 0.4 m grid; the car's footprint centred on the world origin.
sim::Scene clothScene() {
  sim::SceneBuilder b("calibration-cloth");
  const int n = 512, squares = 8;  // 64 px a square in the texture
  cv::Mat checker(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool white = ((x * squares / n) + (y * squares / n)) % 2 == 0;
      checker.at<cv::Vec3b>(y, x) = white ? cv::Vec3b(235, 235, 235) : cv::Vec3b(30, 30, 30);
    }
  const int cloth = b.addMaterial("cloth", {1, 1, 1}, b.addTexture("checker", checker));
  const int pavement = b.addMaterial("pavement", {0.45f, 0.42f, 0.40f});
  b.addGroundQuad("pavement", {-30, -30}, {30, 30}, 0.0f, sim::SemanticClass::kDrivableGround, pavement);
  b.addGroundQuad("cloth", {-6.4f, -4.0f}, {6.4f, 4.0f}, 0.002f, sim::SemanticClass::kDrivableGround, cloth,
                  static_cast<float>(squares * kSquare));
  b.setSky({0.4f, 0.5f, 0.7f}, {0.7f, 0.7f, 0.75f}, {0.3f, 0.3f, 0.3f});
  return b.scene();
}

Eigen::Matrix3d undistortedK(const CameraModel& m) {
  Eigen::Matrix3d K;
  K << m.width() / 4.0, 0, m.width() / 2.0, 0, m.width() / 4.0, m.height() / 2.0, 0, 0, 1;
  return K;
}

// The undistorted image of a fisheye one through K_u (the tools' initUndistortRectifyMap).
cv::Mat undistort(const CameraModel& m, const Eigen::Matrix3d& K_u, const cv::Mat& image) {
  cv::Mat mx(m.height(), m.width(), CV_32F), my(m.height(), m.width(), CV_32F);
  const Eigen::Matrix3d K_inv = K_u.inverse();
  for (int v = 0; v < m.height(); ++v)
    for (int u = 0; u < m.width(); ++u) {
      Eigen::Vector2d px(-1, -1);
      m.project(K_inv * Eigen::Vector3d(u, v, 1), &px);
      mx.at<float>(v, u) = static_cast<float>(px.x());
      my.at<float>(v, u) = static_cast<float>(px.y());
    }
  cv::Mat out;
  cv::remap(image, out, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

struct Calibrated {
  Rig rig;
  std::vector<GroundPoseFit> fits;
  std::vector<cv::Mat> images;
  std::vector<size_t> correspondences;
};

// The workshop procedure on rendered images. With click_error_m > 0, each homography is made as
// the surround-view tools make theirs: from four points only (the corners nearest the four corners
// of the matched region), each clicked in the bird's-eye layout that far off (its pixels are 1 cm).
Calibrated calibrate(double click_error_m) {
  const Rig truth = loadRig("scenes/rigs/default-640x400.yaml");
  const sim::Scene scene = clothScene();
  sim::RenderOptions ro;
  ro.free_space = false;
  ro.sensor.noise = true;
  const sim::Renderer renderer(scene, truth, ro);
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translation().head<2>() = -truth.vehicle.footprintCentre();
  const sim::RenderedFrame frame = renderer.render(T_W_B, 0);
  Calibrated out;
  GroundHomographyCalibration calib;
  calib.name = truth.name;
  calib.vehicle = truth.vehicle;
  for (size_t c = 0; c < truth.cameras.size(); ++c) {
    const RigCamera& cam = truth.cameras[c];
    out.images.push_back(frame.cameras[c].rgb);
    const Eigen::Matrix3d K = undistortedK(*cam.model);
    cv::Mat grey;
    cv::cvtColor(undistort(*cam.model, K, frame.cameras[c].rgb), grey, cv::COLOR_BGR2GRAY);
    const std::vector<cv::Point2f> corners = checkerCorners(grey, grey > 0, 3, 60.0);
    if (const char* dir = std::getenv("VILIVO_CLOTH_PICTURES")) {
      cv::Mat img;
      cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
      for (const cv::Point2f& p : corners) cv::circle(img, p, 2, cv::Scalar(0, 0, 255), -1);
      cv::imwrite(std::string(dir) + "/undistorted_" + cam.name + ".png", img);
    }
    // A first guess 1.5 deg and 5 cm off the mounting.
    Eigen::Isometry3d guess = cam.T_B_C;
    guess.linear() = guess.linear() * Eigen::AngleAxisd(1.5 / kDeg, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    guess.translation() += Eigen::Vector3d(0.03, -0.03, 0.03);
    // Coarse to fine, as a workshop tool does: corners near the camera snapped through the first
    // guess, a homography fitted to them, then farther corners snapped through that homography.
    std::vector<cv::Point2d> img, ground;
    Eigen::Matrix3d H = groundHomography(K, guess);
    for (const double range : {2.5, 3.5, 5.0}) {
      img.clear();
      ground.clear();
      const Eigen::Vector2d o = cam.T_B_C.translation().head<2>();  // where the camera is, roughly
      for (const cv::Point2f& p : corners) {
        const Eigen::Vector3d q = H * Eigen::Vector3d(p.x, p.y, 1);
        if (!(q.z() != 0)) continue;
        const Eigen::Vector2d g = q.head<2>() / q.z();
        if (!g.allFinite() || (g - o).norm() > range) continue;
        // The cloth's corner nearest to it, in B (the world grid shifted by the car's position).
        const Eigen::Vector2d w = g + T_W_B.translation().head<2>();
        const Eigen::Vector2d snapped_w(std::round(w.x() / kSquare) * kSquare, std::round(w.y() / kSquare) * kSquare);
        if ((snapped_w - w).norm() > 0.12 || std::abs(snapped_w.x()) > 6.0 || std::abs(snapped_w.y()) > 3.6) continue;
        const Eigen::Vector2d snapped = snapped_w - T_W_B.translation().head<2>();
        img.emplace_back(p.x, p.y);
        ground.emplace_back(snapped.x(), snapped.y());
      }
      if (img.size() < 6) break;
      const cv::Mat Hcv = cv::findHomography(img, ground, cv::RANSAC, 0.03);
      if (Hcv.empty()) break;
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) H(r, q) = Hcv.at<double>(r, q);
    }
    out.correspondences.push_back(img.size());
    if (img.size() < 12) {
      ADD_FAILURE() << cam.name << ": " << img.size() << " corner correspondences";
      continue;
    }
    if (click_error_m > 0) {
      cv::Point2d lo = ground[0], hi = ground[0];
      for (const cv::Point2d& g : ground) {
        lo = cv::Point2d(std::min(lo.x, g.x), std::min(lo.y, g.y));
        hi = cv::Point2d(std::max(hi.x, g.x), std::max(hi.y, g.y));
      }
      const cv::Point2d targets[4] = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
      const cv::Point2d clicks[4] = {{1.0, -0.7}, {-0.8, 0.9}, {0.7, 0.8}, {-0.9, -0.8}};  // unit offsets
      std::vector<cv::Point2f> from, to;
      for (int k = 0; k < 4; ++k) {
        size_t best = 0;
        for (size_t i = 1; i < ground.size(); ++i)
          if (cv::norm(ground[i] - targets[k]) < cv::norm(ground[best] - targets[k])) best = i;
        from.emplace_back(img[best]);
        to.emplace_back(ground[best] + click_error_m * clicks[k]);
      }
      const cv::Mat H4 = cv::getPerspectiveTransform(from, to);
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) H(r, q) = H4.at<double>(r, q);
    }
    calib.cameras.push_back({cam.name, cam.model, K, H, {}});
  }
  out.rig = rigFromGroundHomographies(calib, "cloth", &out.fits);
  return out;
}

// `calib measure`'s check of a surround view of the cloth, printed.
SurroundViewCheck measure(const SurroundView& view, const std::vector<cv::Mat>& images) {
  SurroundViewCheckOptions o;
  o.min_contrast = 60.0;
  const SurroundViewCheck m = checkSurroundView(view, images, o);
  for (const BandSquares& b : m.bands)
    std::printf("%-6s squares %.2f cm (%zu pairs)\n", b.camera.c_str(), 100 * b.square_m, b.pairs);
  for (const SeamOffset& s : m.seams)
    std::printf("%s-%s seam %.2f cm median (%zu corners)\n", s.camera_a.c_str(), s.camera_b.c_str(), 100 * s.median_m,
                s.matches);
  return m;
}

// Measured (2026-12-22): extrinsics 0.6-1.9 mm and 0.013-0.104 deg off, squares within 0.15 %,
// seams 0.7-1.3 cm; asserted: 1 cm, 0.2 deg, 1 %, 2 cm (issue 22).
TEST(CalibrationCloth, HomographiesFromRenderedCornersGiveTheExtrinsicsSquaresAndSeams) {
  const Rig truth = loadRig("scenes/rigs/default-640x400.yaml");
  const Calibrated c = calibrate(0.0);
  ASSERT_EQ(c.rig.cameras.size(), truth.cameras.size());
  for (size_t i = 0; i < truth.cameras.size(); ++i) {
    const double dt = (c.rig.cameras[i].T_B_C.translation() - truth.cameras[i].T_B_C.translation()).norm();
    const double dr = rotationAngle(c.rig.cameras[i].T_B_C.linear().transpose() * truth.cameras[i].T_B_C.linear()) * kDeg;
    std::printf("%-6s %zu corners: extrinsics %.1f mm %.3f deg off, fit %.2f cm RMS on the ground\n",
                truth.cameras[i].name.c_str(), c.correspondences[i], dt * 1e3, dr, 100 * c.fits[i].ground_rms_m);
    EXPECT_LT(dt, 0.01) << truth.cameras[i].name;
    EXPECT_LT(dr, 0.2) << truth.cameras[i].name;
  }
  const SurroundView view(c.rig);
  const SurroundViewCheck m = measure(view, c.images);
  for (const BandSquares& b : m.bands) {
    EXPECT_GE(b.pairs, 10u) << b.camera;
    EXPECT_NEAR(b.square_m, kSquare, 0.01 * kSquare) << b.camera;
  }
  for (const SeamOffset& s : m.seams) {
    EXPECT_GE(s.matches, 5u) << s.camera_a << "-" << s.camera_b;
    EXPECT_LT(s.median_m, 0.02) << s.camera_a << "-" << s.camera_b;
  }
  if (const char* dir = std::getenv("VILIVO_CLOTH_PICTURES")) cv::imwrite(std::string(dir) + "/cloth_surround_view.png", view.render(c.images));

  // The same from the fitted homographies themselves (the rig keeps them).
  SurroundViewOptions by_h;
  by_h.ground_mapping = GroundMapping::kHomography;
  const SurroundViewCheck mh = measure(SurroundView(c.rig, by_h), c.images);
  for (const BandSquares& b : mh.bands) EXPECT_NEAR(b.square_m, kSquare, 0.01 * kSquare) << b.camera;
  for (const SeamOffset& s : mh.seams) {
    EXPECT_GE(s.matches, 5u) << s.camera_a << "-" << s.camera_b;
    EXPECT_LT(s.median_m, 0.02) << s.camera_a << "-" << s.camera_b;
  }
}

// Homographies as the surround-view tools make them, from four points each clicked 1.5 cm off in
// the layout: 1-6 % off orthogonal, as real ones are (../shared's: 1.5-4 %). A four-point homography
// with such clicks is no camera pose (the fit's residual: 1-13 cm RMS on the ground), so the exact
// case's bounds cannot hold; measured (2026-12-22): squares within 1.4 %, seams 6.1-10.0 cm.
// Asserted: squares within 3 % and seams under 12 cm.
TEST(CalibrationCloth, FourClickHomographiesStillGiveAUsableSurroundView) {
  const Calibrated c = calibrate(0.015);
  for (size_t i = 0; i < c.fits.size(); ++i) {
    std::printf("%-6s columns ratio %.4f cosine %.4f, fit %.2f cm RMS on the ground\n", c.rig.cameras[i].name.c_str(),
                c.fits[i].norm_ratio, c.fits[i].cosine, 100 * c.fits[i].ground_rms_m);
    EXPECT_GT(std::abs(c.fits[i].norm_ratio - 1.0) + std::abs(c.fits[i].cosine), 1e-3) << "not perturbed";
  }
  const SurroundViewCheck m = measure(SurroundView(c.rig), c.images);
  for (const BandSquares& b : m.bands) {
    EXPECT_NEAR(b.square_m, kSquare, 0.03 * kSquare) << b.camera;
  }
  for (const SeamOffset& s : m.seams) {
    EXPECT_LT(s.median_m, 0.12) << s.camera_a << "-" << s.camera_b;
  }
}

}  // namespace
}  // namespace vilivo
