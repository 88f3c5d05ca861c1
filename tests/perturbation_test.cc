// A scenario's perturbations end to end (issue 25): each one has a test that fails without it.
//  - a camera knocked 2 degrees in yaw: the surround view's seam with its neighbour opens (the two
//    cameras' views of the ground both see are shifted against each other);
//  - dropouts: the stream delivers the missing, black and frozen images the model draws, the
//    dataset leaves the missing ones out (manifest's dropped_images) and the odometry's
//    diagnostics count each kind in the frames where it happened;
//  - a dead camera: its sector of the virtual scan empty, not a wall around the car;
//  - sun glare: brighter towards the sun in the cameras that look near it;
//  - CAN timing and wheel slip: the messages' stamps and wheel speeds;
//  - determinism: the same bytes on one thread and on two, with every perturbation on.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/dataset/dataset_writer.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/dataset/dataset_verify.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo::sim {
namespace {

namespace fs = std::filesystem;

// A short straight in the lot at 10 Hz, with a perturbations block.
Scenario lot(const std::string& perturbations, double length = 2.0) {
  const std::string root = fs::current_path().string();
  return parseScenario("scene: " + root + "/scenes/outdoor-lot.glb\nrig: " + root +
                           "/scenes/rigs/default-640x400.yaml\nseed: 5\nrates: {camera_hz: 10, can_hz: 30}\n"
                           "noise: {wheel_speed: {stddev: 0.01}}\n"
                           "limits: {accel: 0.8, decel: 0.8, lateral_accel: 1}\nspeed: {max: 0.8}\n"
                           "start: {x: -20, y: 0, yaw_deg: 0}\npath:\n  - straight: " +
                           std::to_string(length) + "\n" + perturbations,
                       "lot.yaml", "");
}

// How far apart the front and the left camera put the ground they both see, in bird's-eye pixels:
// each camera's view of the overlap drawn on its own (its grey at the pixel's ground point), and
// the shift between the two by phase correlation. Near zero where the cameras are where the
// calibration says.
double seamOffsetPx(const SurroundView& view, const std::vector<cv::Mat>& rgb) {
  std::vector<cv::Mat> grey(rgb.size());
  for (size_t c = 0; c < rgb.size(); ++c) cv::cvtColor(rgb[c], grey[c], cv::COLOR_BGR2GRAY);
  int front = -1, left = -1;
  for (size_t c = 0; c < view.cameraCount(); ++c) {
    if (view.cameraName(c) == "front") front = static_cast<int>(c);
    if (view.cameraName(c) == "left") left = static_cast<int>(c);
  }
  const auto sample = [&](int c, const Eigen::Vector2d& px) {
    cv::Mat patch;
    cv::getRectSubPix(grey[static_cast<size_t>(c)], {1, 1}, cv::Point2f(float(px.x()), float(px.y())), patch, CV_32F);
    return patch.at<float>(0, 0);
  };
  cv::Mat a(view.size(), view.size(), CV_32F, cv::Scalar(0)), b = a.clone(), in(a.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < view.size(); ++v)
    for (int u = 0; u < view.size(); ++u) {
      const Eigen::Vector2d* pa = nullptr;
      const Eigen::Vector2d* pb = nullptr;
      const std::vector<SurroundView::Tap> taps = view.views(u, v);
      for (const SurroundView::Tap& t : taps) {
        if (t.camera == front) pa = &t.px;
        if (t.camera == left) pb = &t.px;
      }
      if (!pa || !pb) continue;
      a.at<float>(v, u) = sample(front, *pa);
      b.at<float>(v, u) = sample(left, *pb);
      in.at<uint8_t>(v, u) = 255;
    }
  const cv::Rect box = cv::boundingRect(in);
  EXPECT_GT(box.area(), 2000);
  // The overlap's bounding box, each view less its mean and zero outside the overlap.
  cv::Mat wa = a(box).clone(), wb = b(box).clone();
  wa -= cv::mean(wa, in(box));
  wb -= cv::mean(wb, in(box));
  wa.setTo(0, ~in(box));
  wb.setTo(0, ~in(box));
  cv::Mat window;
  cv::createHanningWindow(window, wa.size(), CV_32F);
  const cv::Point2d shift = cv::phaseCorrelate(wa, wb, window);
  return std::hypot(shift.x, shift.y);
}

TEST(Perturbations, AKnockedCameraOpensTheSeamInTheSurroundView) {
  const Scenario ok = lot("");
  const Scenario knocked = lot("perturbations: {camera_mount: {front: {yaw_deg: 2}}}\n");
  const RenderedSequence a(ok, 320, 200), b(knocked, 320, 200);
  // The calibration the odometry reads is the rig's in both.
  EXPECT_TRUE(a.rig().cameras[0].T_B_C.isApprox(b.rig().cameras[0].T_B_C, 0.0));
  const SurroundView view(a.rig());
  const double ok_px = seamOffsetPx(view, a.frame(3).rgb), knocked_px = seamOffsetPx(view, b.frame(3).rgb);
  EXPECT_LT(ok_px, 0.6) << "calibrated";
  EXPECT_GT(knocked_px, 1.5) << "the front camera 2 deg off";
  std::printf("seam offset: %.2f px calibrated, %.2f px with the front camera 2 deg off in yaw\n", ok_px, knocked_px);
  // The other cameras are untouched.
  EXPECT_EQ(cv::norm(a.frame(3).rgb[1], b.frame(3).rgb[1], cv::NORM_INF), 0.0);
}

TEST(Perturbations, DropoutsReachTheStreamTheDatasetAndTheDiagnostics) {
  const Scenario s = lot("perturbations: {seed: 9, dropouts: {rate: 0.3, burst_frames: 2}}\n", 3.0);
  const RenderedSequence seq(s, 160, 100);
  const Perturbations& p = s.perturbations;
  std::map<CameraFault, int> seen;
  for (size_t f = 0; f < seq.frameCount(); ++f) {
    const SequenceFrame fr = seq.frame(f);
    for (size_t c = 0; c < fr.rgb.size(); ++c) {
      const CameraFault k = p.cameraFault(f, c, seq.rig().cameras[c].name);
      ++seen[k];
      switch (k) {
        case CameraFault::kNone:
          EXPECT_GT(cv::countNonZero(fr.rgb[c].reshape(1)), 0);
          break;
        case CameraFault::kMissing:
          EXPECT_TRUE(fr.rgb[c].empty()) << f << " " << c;
          EXPECT_EQ(cv::countNonZero(fr.label[c]), 0);
          break;
        case CameraFault::kBlack:
          EXPECT_EQ(cv::countNonZero(fr.rgb[c].reshape(1)), 0) << f << " " << c;
          EXPECT_EQ(cv::countNonZero(fr.label[c]), 0);
          break;
        case CameraFault::kFrozen: {
          const SequenceFrame src = seq.frame(p.frozenSource(f, c, seq.rig().cameras[c].name));
          EXPECT_EQ(cv::norm(fr.rgb[c], src.rgb[c], cv::NORM_INF), 0.0) << f << " " << c;
          EXPECT_EQ(cv::norm(fr.label[c], src.label[c], cv::NORM_INF), 0.0);
          break;
        }
      }
    }
  }
  for (CameraFault k : {CameraFault::kMissing, CameraFault::kBlack, CameraFault::kFrozen})
    EXPECT_GT(seen[k], 2) << cameraFaultName(k);

  // The odometry finds each kind in its frame.
  OdometryOptions o;
  o.segmenter = "ground-truth";
  const OdometryRun run = runOdometryModes(seq, o, {"feature"}).front();
  ASSERT_EQ(run.frames.size(), seq.frameCount());
  for (size_t f = 0; f < seq.frameCount(); ++f) {
    int want[4] = {};
    for (size_t c = 0; c < seq.rig().cameras.size(); ++c)
      ++want[static_cast<int>(p.cameraFault(f, c, seq.rig().cameras[c].name))];
    EXPECT_EQ(run.frames[f].missing_images, want[1]) << f;
    EXPECT_EQ(run.frames[f].frozen_images, want[2]) << f;
    EXPECT_EQ(run.frames[f].black_images, want[3]) << f;
  }

  // The dataset leaves the missing images out and says so; the reader gives them empty.
  const fs::path dir = fs::path(::testing::TempDir()) / ("perturbation_dropouts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriterOptions wo;
  wo.width = 160;
  wo.height = 100;
  ASSERT_TRUE(writeDataset(s, dir.string(), wo).complete);
  const nlohmann::json m = nlohmann::json::parse(readFile((dir / "manifest.json").string()));
  EXPECT_EQ(m["dropped_images"].size(), static_cast<size_t>(seen[CameraFault::kMissing]));
  EXPECT_EQ(m["perturbations"]["dropouts"]["rate"], 0.3);
  const DatasetReader d(dir.string());
  EXPECT_EQ(d.droppedImages(), static_cast<size_t>(seen[CameraFault::kMissing]));
  for (const auto& rel : m["dropped_images"]) EXPECT_FALSE(fs::exists(dir / rel.get<std::string>()));
  for (size_t f = 0; f < d.frameCount(); ++f) {
    const SequenceFrame fr = d.frame(f), st = seq.frame(f);
    for (size_t c = 0; c < fr.rgb.size(); ++c) {
      ASSERT_EQ(fr.rgb[c].empty(), st.rgb[c].empty()) << f << " " << c;
      if (!fr.rgb[c].empty()) {
        EXPECT_EQ(cv::norm(fr.rgb[c], st.rgb[c], cv::NORM_INF), 0.0);
      }
    }
  }
  EXPECT_NO_THROW(verifyDataset(dir.string()));
  fs::remove_all(dir);
}

// A dead camera's ground is unobserved, not an obstacle: with the left camera (the parked cars) black in every
// frame the scan has no more points than with it working (its sector's obstacles are gone), where
// labels of "nothing" taken for obstacles would wall the car in and fill every bin of the sector.
TEST(Perturbations, ADeadCameraLeavesItsSectorOfTheScanEmpty) {
  const RenderedSequence ok(lot(""), 320, 200);
  const RenderedSequence dead(lot("perturbations: {dropouts: {rate: 1, kinds: [black], cameras: [left]}}\n"), 320, 200);
  OdometryOptions o;
  o.segmenter = "ground-truth";
  const OdometryRun a = runOdometryModes(ok, o, {"scan"}).front(), b = runOdometryModes(dead, o, {"scan"}).front();
  ASSERT_EQ(a.frames.size(), b.frames.size());
  int fewer = 0;
  for (size_t f = 0; f < a.frames.size(); ++f) {
    EXPECT_EQ(b.frames[f].black_images, 1) << f;
    EXPECT_LE(b.frames[f].tracker.scan_points, a.frames[f].tracker.scan_points) << f;
    fewer += b.frames[f].tracker.scan_points < a.frames[f].tracker.scan_points;
  }
  EXPECT_GT(fewer, static_cast<int>(a.frames.size()) / 2);
}

TEST(Perturbations, SunGlareBrightensTheCamerasFacingTheSunOnly) {
  // In the lot at the start of the drive east the sun stands to the east-south-east, above the
  // front and right cameras' fields of view (their glare spills in), behind the rear one.
  const RenderedSequence plain(lot(""), 320, 200), glare(lot("perturbations: {sun_glare: {strength: 1.5}}\n"), 320, 200);
  const SequenceFrame a = plain.frame(0), b = glare.frame(0);
  EXPECT_GT(cv::mean(b.rgb[0])[0], cv::mean(a.rgb[0])[0] + 2.0) << "front";
  EXPECT_EQ(cv::norm(a.rgb[1], b.rgb[1], cv::NORM_INF), 0.0) << "rear";
  EXPECT_EQ(cv::norm(a.label[0], b.label[0], cv::NORM_INF), 0.0) << "the labels are the scene's";
  // Brightest towards the sun: the top right of the front image gains more than its bottom left.
  cv::Mat d;
  cv::absdiff(b.rgb[0], a.rgb[0], d);
  const cv::Rect top_right(d.cols / 2, 0, d.cols / 2, d.rows / 3), bottom_left(0, 2 * d.rows / 3, d.cols / 2, d.rows / 3);
  EXPECT_GT(cv::mean(d(top_right))[0], 2.0 * cv::mean(d(bottom_left))[0]);
}

TEST(Perturbations, CanTimingAndWheelSlipReachTheMessages) {
  const Scenario plain = lot("", 6.0);
  const Scenario late = lot("perturbations: {can: {time_offset_s: 0.05, jitter_s: 0.002}, wheel_slip: "
                            "[{from_s: 2, to_s: 4, slip: 0.2}]}\n",
                            6.0);
  const RenderedSequence a(plain, 160, 100), b(late, 160, 100);
  ASSERT_EQ(a.odometry().size(), b.odometry().size());
  int slipped = 0;
  for (size_t k = 0; k < a.odometry().size(); ++k) {
    const CanSample &x = a.odometry()[k], &y = b.odometry()[k];
    EXPECT_NEAR(y.timestamp - x.timestamp, 0.05, 0.006 + 1e-6) << k;
    EXPECT_NE(y.timestamp - x.timestamp, 0.05);  // jittered
    EXPECT_EQ(x.yaw_rate, y.yaw_rate);
    if (x.timestamp > 2.0 && x.timestamp < 4.0) {
      // Same noise draws: the slip scales the true speed, the noise is added after.
      EXPECT_NEAR(y.wheel_speed - x.wheel_speed, 0.2 * (x.wheel_speed), 0.03) << k;
      slipped += std::abs(x.wheel_speed) > 0.3;
    } else if (x.timestamp < 1.99 || x.timestamp > 4.01) {
      EXPECT_EQ(x.wheel_speed, y.wheel_speed) << k;
    }
  }
  EXPECT_GT(slipped, 20);
}

TEST(Perturbations, TheSameBytesOnAnyThreadCount) {
  const Scenario s = loadScenario("tests/data/e2e/lot-perturbed-10s.yaml");  // every perturbation
  const fs::path base = fs::path(::testing::TempDir()) / ("perturbation_threads_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::map<std::string, std::string> trees[2];
  for (int t = 1; t <= 2; ++t) {
    WriterOptions wo;
    wo.width = 160;
    wo.height = 100;
    wo.threads = t;
    wo.end_frame = 20;  // the first 20 frames (no manifest: the rest is not rendered)
    const fs::path dir = base / std::to_string(t);
    ASSERT_EQ(writeDataset(s, dir.string(), wo).rendered, 20u);
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) trees[t - 1][fs::relative(e.path(), dir).string()] = readFile(e.path().string());
  }
  EXPECT_GT(trees[0].size(), 120u);
  EXPECT_EQ(trees[0].size(), trees[1].size());
  EXPECT_TRUE(trees[0] == trees[1]);
  // The perturbations change the images against an unperturbed render.
  const RenderedSequence plain(loadScenario("tests/data/e2e/lot-10s.yaml"), 160, 100), perturbed(s, 160, 100);
  int compared = 0;
  for (size_t f = 0; f < plain.frameCount() && compared < 3; ++f) {
    if (s.perturbations.cameraFault(f, 0, "front") != CameraFault::kNone) continue;
    EXPECT_GT(cv::norm(plain.frame(f).rgb[0], perturbed.frame(f).rgb[0], cv::NORM_L1), 0.0) << f;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
  fs::remove_all(base);
}

}  // namespace
}  // namespace vilivo::sim
