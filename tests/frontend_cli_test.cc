// `vilivo frontend` on a one-frame dataset rendered here: the pictures and numbers it writes, and
// its messages on bad input (exit status 2, naming the file and the camera).
#include <gtest/gtest.h>

#include "tests/cli_run.h"
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/render/renderer.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/se3.h"
#include "vilivo/frontend/ground_homography.h"

namespace vilivo {
namespace {

namespace fs = std::filesystem;

using cli_testing::CliRun;

CliRun vilivoCli(const std::string& args) {
  const CliRun r = cli_testing::runCli(args);
  EXPECT_GE(r.exit_code, 0) << args << " died: " << r.output;
  return r;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A one-frame dataset in the layout of docs/dataset-format.md (no manifest: the inspection
// command accepts an incomplete dataset).
class FrontendCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("vilivo_frontend_cli_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
    fs::create_directories(*dir_ / "calibration");
    fs::copy_file("scenes/rigs/default-640x400.yaml", *dir_ / "calibration" / "rig.yaml");
    writeFileAtomic((*dir_ / "frames.csv").string(), "frame,timestamp\n0,0.040000000\n");
    writeFileAtomic((*dir_ / "groundtruth.tum").string(), "0.04 0 0 0 0 0 0 1\n");
    sim::Scene scene = sim::test_scenes::parkingLot();
    scene.textures[0] = sim::test_scenes::grainTexture(64, 7, 110, 60);
    const sim::Renderer renderer(scene, rig);
    const sim::RenderedFrame f = renderer.render(Eigen::Isometry3d::Identity(), 0);
    for (const sim::CameraImages& c : f.cameras) {
      fs::create_directories(*dir_ / "cameras" / c.camera / "rgb");
      fs::create_directories(*dir_ / "cameras" / c.camera / "label");
      cv::imwrite((*dir_ / "cameras" / c.camera / "rgb" / "000000.png").string(), c.rgb);
      cv::imwrite((*dir_ / "cameras" / c.camera / "label" / "000000.png").string(), c.label);
    }
    fs::create_directories(*dir_ / "free_space");
    cv::imwrite((*dir_ / "free_space" / "000000.png").string(), f.free_space);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string dir() { return dir_->string(); }
  static std::string frontRgb() { return (*dir_ / "cameras/front/rgb/000000.png").string(); }

  static fs::path* dir_;
};
fs::path* FrontendCliTest::dir_ = nullptr;

// The five pictures, the CSM scan and the report; the scan error against the exact scan is the
// ground-truth segmenter's (median under one pixel, measured 0.000 m), the true pose is carried.
TEST_F(FrontendCliTest, WritesThePicturesTheScanAndTheReport) {
  const std::string out = dir() + "/out";
  const CliRun r = vilivoCli("frontend " + dir() + " --frame 0 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"surround_view.png", "mask.png", "mask_overlay.png", "scan.png",
                        "features.png"}) {
    const cv::Mat img = cv::imread(out + "/" + f, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_EQ(img.rows, 384) << f;
    EXPECT_EQ(img.cols, 384) << f;
  }
  const nlohmann::json rep = nlohmann::json::parse(readFile(out + "/frontend.json"));
  EXPECT_EQ(rep["segmenter"], "ground-truth");
  EXPECT_GT(rep["scan_valid_rays"].get<int>(), 100);
  EXPECT_GT(rep["features"].get<int>(), 300);
  EXPECT_LT(rep["range_error"]["median_m"].get<double>(), 0.04);
  EXPECT_GT(rep["iou"].get<double>(), 0.8);
  const nlohmann::json scan = nlohmann::json::parse(readFile(out + "/scan.json"));
  EXPECT_EQ(scan["nrays"], 360);
  EXPECT_EQ(scan["true_pose"][0].get<double>(), 0.0);

  const CliRun n = vilivoCli("frontend " + dir() + " --frame 0 --segmenter noisy --seed 3 -o " + out);
  ASSERT_EQ(n.exit_code, 0) << n.output;
  EXPECT_TRUE(has(n.output, "noisy segmenter")) << n.output;
}

TEST_F(FrontendCliTest, BadImagesNameTheFile) {
  const std::string out = dir() + "/bad";
  const std::string saved = readFile(frontRgb());
  // Corrupt.
  writeFileAtomic(frontRgb(), "not a png");
  CliRun r = vilivoCli("frontend " + dir() + " --frame 0 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "cameras/front/rgb/000000.png") && has(r.output, "corrupt")) << r.output;
  // The wrong size.
  cv::imwrite(frontRgb(), cv::Mat(200, 320, CV_8UC3, cv::Scalar(1, 2, 3)));
  r = vilivoCli("frontend " + dir() + " --frame 0 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "cameras/front/rgb/000000.png") && has(r.output, "320x200")) << r.output;
  // Missing.
  fs::remove(frontRgb());
  r = vilivoCli("frontend " + dir() + " --frame 0 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "cameras/front/rgb/000000.png") && has(r.output, "missing")) << r.output;
  writeFileAtomic(frontRgb(), saved);
  // A frame the dataset does not have.
  r = vilivoCli("frontend " + dir() + " --frame 5 -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "--frame")) << r.output;
}

TEST_F(FrontendCliTest, BadCalibrationsNameTheFileAndCamera) {
  const std::string out = dir() + "/bad";
  Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  // Without the left camera.
  Rig three = rig;
  three.cameras.erase(three.cameras.begin() + 2);
  const std::string three_path = dir() + "/three.yaml";
  saveRig(three_path, three);
  CliRun r = vilivoCli("frontend " + dir() + " --frame 0 --calibration " + three_path + " -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "three.yaml") && has(r.output, "'left'")) << r.output;
  // A ground-homography calibration whose rear homography does not map the ground.
  GroundHomographyCalibration c;
  c.name = "test";
  c.vehicle = rig.vehicle;
  for (const RigCamera& rc : rig.cameras) {
    Eigen::Matrix3d K;
    K << 160, 0, 320, 0, 160, 200, 0, 0, 1;
    c.cameras.push_back({rc.name, rc.model, K, groundHomography(K, rc.T_B_C), {}});
  }
  const std::string good_path = dir() + "/homographies.yaml";
  writeFileAtomic(good_path, formatGroundHomographyCalibration(c));
  r = vilivoCli("frontend " + dir() + " --frame 0 --calibration " + good_path + " -o " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  c.cameras[1].H_ground_from_undistorted.col(0) *= 1.5;
  const std::string bad_path = dir() + "/bad_homographies.yaml";
  writeFileAtomic(bad_path, formatGroundHomographyCalibration(c));
  r = vilivoCli("frontend " + dir() + " --frame 0 --calibration " + bad_path + " -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(has(r.output, "bad_homographies.yaml") &&
              has(r.output, "cameras[rear].H_ground_from_undistorted"))
      << r.output;
}

}  // namespace
}  // namespace vilivo
