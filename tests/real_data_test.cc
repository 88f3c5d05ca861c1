// Real fisheye images and the calibration files of an open surround-view tool
// (../shared/data/real-surround-view, never copied into the repo; skipped where it is absent):
// imported with `calib import --opencv-fisheye`, measured with `calib measure`, and run through
// `surround-view` (issue 22). Figures in docs/real-data.md.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>

#include "tests/cli_run.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/rig.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

const std::string kData = "../shared/data/real-surround-view";

class RealSurroundView : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kData + "/yaml/front.yaml")) GTEST_SKIP() << kData << " is absent: no real images to test on";
    dir = fs::path(::testing::TempDir()) / ("real_surround_view_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  std::string images() const {
    return "front=" + kData + "/images/front.png rear=" + kData + "/images/back.png left=" + kData +
           "/images/left.png right=" + kData + "/images/right.png";
  }
  cli_testing::CliRun import() const {
    return cli_testing::runCli("calib import --opencv-fisheye front=" + kData + "/yaml/front.yaml,rear=" + kData +
                               "/yaml/back.yaml,left=" + kData + "/yaml/left.yaml,right=" + kData +
                               "/yaml/right.yaml --layout tests/data/real-surround-view/layout.yaml --name real "
                               "--homography-out " + (dir / "homographies.yaml").string() + " -o " +
                               (dir / "rig.yaml").string());
  }
  fs::path dir;
};

// The import: a rig that `calib check` accepts, the left lens's field of view clamped with a
// warning (its polynomial stops growing at 87 deg), every camera's fit residual printed.
TEST_F(RealSurroundView, ImportMakesARigAndSaysWhatItAssumed) {
  const cli_testing::CliRun r = import();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("left.yaml: fov_deg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("clamped from 190.0 to 173.8"), std::string::npos) << r.output;
  for (const char* cam : {"front", "rear", "left", "right"})
    EXPECT_NE(r.output.find(std::string(cam) + " "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cm RMS on the ground"), std::string::npos) << r.output;
  for (const char* file : {"rig.yaml", "homographies.yaml"}) {
    const cli_testing::CliRun c = cli_testing::runCli("calib check " + (dir / file).string());
    EXPECT_EQ(c.exit_code, 0) << file << ": " << c.output;
  }
}

// Squares and seams of the real cloth as `calib measure` gives them.
nlohmann::json measure(const std::string& rig, const std::string& images, const std::string& extra,
                       const fs::path& dir) {
  const cli_testing::CliRun r = cli_testing::runCli("calib measure --rig " + rig + " " + extra +
                                                    " " + images + " -o " + (dir / "measure.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  return nlohmann::json::parse(readFile((dir / "measure.json").string()));
}

// The surround view of the real cloth: its 40 cm squares within 3 % in every camera's part of the
// view, the corners of neighbouring cameras at most 5 cm apart (median over the four seams; each
// seam under 7 cm). Measured (2026-12-22): squares -0.1 to -1.5 %, seams 3.5-5.9 cm, median 4.2.
TEST_F(RealSurroundView, SquaresAndSeamsOfTheImportedCalibration) {
  ASSERT_EQ(import().exit_code, 0);
  const nlohmann::json m = measure((dir / "rig.yaml").string(), images(), "", dir);
  ASSERT_EQ(m["bands"].size(), 4u);
  for (const auto& b : m["bands"]) {
    EXPECT_GE(b["pairs"].get<int>(), 5) << b.dump();
    EXPECT_NEAR(b["square_m"].get<double>(), 0.4, 0.4 * 0.03) << b.dump();
  }
  ASSERT_EQ(m["seams"].size(), 4u);
  std::vector<double> medians;
  for (const auto& s : m["seams"]) {
    EXPECT_GE(s["matches"].get<int>(), 10) << s.dump();
    EXPECT_LT(s["median_m"].get<double>(), 0.07) << s.dump();
    medians.push_back(s["median_m"].get<double>());
  }
  std::sort(medians.begin(), medians.end());
  EXPECT_LE(0.5 * (medians[1] + medians[2]), 0.05);
}

// The surround view straight from the workshop's homographies (kept in the imported rig): the tool's
// own mapping, closer than the nearest rigid poses where those explain a homography to 3-5 cm:
// squares within 1 %, every seam at most 5 cm median. Measured (2026-12-22): squares -0.9 to 0.0 %,
// seams 3.7-4.1 cm.
TEST_F(RealSurroundView, SurroundViewFromTheHomographies) {
  ASSERT_EQ(import().exit_code, 0);
  const nlohmann::json m = measure((dir / "rig.yaml").string(), images(), "--ground-mapping homography", dir);
  ASSERT_EQ(m["bands"].size(), 4u);
  for (const auto& b : m["bands"]) {
    EXPECT_GE(b["pairs"].get<int>(), 5) << b.dump();
    EXPECT_NEAR(b["square_m"].get<double>(), 0.4, 0.4 * 0.01) << b.dump();
  }
  ASSERT_EQ(m["seams"].size(), 4u);
  for (const auto& s : m["seams"]) {
    EXPECT_GE(s["matches"].get<int>(), 10) << s.dump();
    EXPECT_LE(s["median_m"].get<double>(), 0.05) << s.dump();
  }
}

// Two commands from the files to the front end's outputs: the surround view, the onnx network's
// free space, the virtual scan and the features, for images that are not a dataset.
TEST_F(RealSurroundView, SurroundViewOfAnyImages) {
  ASSERT_EQ(import().exit_code, 0);
  const fs::path out = dir / "sv";
  const cli_testing::CliRun r =
      cli_testing::runCli("surround-view --rig " + (dir / "rig.yaml").string() + " " + images() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"surround_view.png", "mask.png", "mask_overlay.png", "scan.png", "features.png", "scan.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const nlohmann::json rep = nlohmann::json::parse(readFile((out / "frontend.json").string()));
  EXPECT_EQ(rep["segmenter"], "onnx");
  EXPECT_GT(rep["features"].get<int>(), 100);
  EXPECT_GT(rep["scan_valid_rays"].get<int>(), 50);
  // Images in rig order work too; a missing one is named.
  const std::string bad = cli_testing::runCli("surround-view --rig " + (dir / "rig.yaml").string() + " " + kData +
                                              "/images/front.png -o " + out.string()).output;
  EXPECT_NE(bad.find("4 images"), std::string::npos) << bad;
}

// The car's body masked: `calib mask` gives each camera the pixels that see the vehicle, and
// the surround view leaves the ground beside the footprint unobserved (black) instead of showing
// bumpers, doors and sills there. Measured on a ring 5-20 cm beyond the footprint: 96.4 % black
// with the masks; without them 0.0 % (the body blended in as if it were ground).
TEST_F(RealSurroundView, TheCarBodyIsMasked) {
  ASSERT_EQ(import().exit_code, 0);
  const cli_testing::CliRun m = cli_testing::runCli("calib mask --rig " + (dir / "rig.yaml").string() + " -o " +
                                                    (dir / "masked.yaml").string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  const Rig rig = loadRig((dir / "masked.yaml").string());
  for (const RigCamera& c : rig.cameras) EXPECT_GE(c.body_mask_px.size(), 3u) << c.name;
  const auto ringBlack = [&](const std::string& rig_file, const std::string& out) {
    const cli_testing::CliRun r = cli_testing::runCli("surround-view --segmenter none --rig " + rig_file + " " +
                                                      images() + " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const cv::Mat bev = cv::imread(out + "/surround_view.png", cv::IMREAD_COLOR);
    const BevGrid grid(rig.vehicle.footprintCentre());
    const double hl = 0.5 * rig.vehicle.length, hw = 0.5 * rig.vehicle.width;
    size_t n = 0, black = 0;
    for (int v = 0; v < bev.rows; ++v)
      for (int u = 0; u < bev.cols; ++u) {
        const Eigen::Vector2d p = grid.pixelToBase(Eigen::Vector2d(u, v)) - rig.vehicle.footprintCentre();
        const double beyond = std::max(std::abs(p.x()) - hl, std::abs(p.y()) - hw);
        if (beyond < 0.05 || beyond > 0.2) continue;
        ++n;
        black += bev.at<cv::Vec3b>(v, u) == cv::Vec3b(0, 0, 0);
      }
    return static_cast<double>(black) / static_cast<double>(n);
  };
  const double masked = ringBlack((dir / "masked.yaml").string(), (dir / "masked").string());
  const double bare = ringBlack((dir / "rig.yaml").string(), (dir / "bare").string());
  std::printf("ring beside the footprint unobserved: %.1f %% with the masks, %.1f %% without\n", 100 * masked, 100 * bare);
  EXPECT_GT(masked, 0.9);
  EXPECT_LT(bare, 0.2);
}

}  // namespace
}  // namespace vilivo
