// Tests of the dataset writer and DatasetReader on a tiny render (160 x 100, 10 Hz): the reader
// gives back what was written, the manifest's checksums hold, split renders (--frames) give the
// same bytes as one run, and a folder holding another dataset is refused.
#include "sim/dataset/dataset_writer.h"

#include "vilivo/dataset/dataset_verify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/dataset/euroc_export.h"

namespace vilivo::sim {
namespace {

namespace fs = std::filesystem;

std::string tinyScenario(double length) {
  const std::string root = fs::current_path().string();
  return "scene: " + root + "/scenes/outdoor-lot.glb\nrig: " + root +
         "/scenes/rigs/default-640x400.yaml\nseed: 5\nrates: {camera_hz: 10, can_hz: 30}\n"
         "limits: {accel: 0.8, decel: 0.8, lateral_accel: 1}\nspeed: {max: 0.8}\n"
         "start: {x: -20, y: 0, yaw_deg: 0}\npath:\n  - straight: " +
         std::to_string(length) + "\n";
}

std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readFile(e.path().string());
  return out;
}

// The writer's options with cameras at 160x100: small frames, fast tests.
WriterOptions smallImages() {
  WriterOptions o;
  o.width = 160;
  o.height = 100;
  return o;
}

class DatasetWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("dataset_writer_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));  // two builds' suites may run at once
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DatasetWriterTest, WritesWhatTheReaderReadsBack) {
  const Scenario s = parseScenario(tinyScenario(2.0), "tiny.yaml", "");
  WriterOptions o = smallImages();
  o.threads = 2;
  const WriterResult r = writeDataset(s, (dir_ / "a").string(), o);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.rendered, r.frames);
  const DatasetReader d((dir_ / "a").string());
  ASSERT_EQ(d.frameCount(), r.frames);
  EXPECT_EQ(d.groundTruth().size(), d.frameCount());
  EXPECT_NEAR(d.timestamp(1) - d.timestamp(0), 0.1, 1e-9);
  EXPECT_NEAR(d.odometry()[1].timestamp - d.odometry()[0].timestamp, 1.0 / 30, 1e-9);
  EXPECT_EQ(d.rig().cameras.size(), 4u);
  const cv::Mat rgb = d.rgb("front", d.frameCount() / 2);
  EXPECT_EQ(rgb.cols, 160);
  EXPECT_EQ(rgb.rows, 100);
  EXPECT_EQ(d.label("left", 0).type(), CV_8UC1);
  EXPECT_EQ(d.freeSpace(0).cols, 384);
  EXPECT_GT(cv::countNonZero(d.freeSpace(0) == 255), 1000);
  // Ground truth ends 2 m ahead.
  EXPECT_NEAR(d.groundTruth().back().T_W_B.translation().x(), -18.0, 0.01);
  // The manifest's checksums hold for every file.
  const auto m = nlohmann::json::parse(readFile((dir_ / "a" / "manifest.json").string()));
  EXPECT_EQ(m["frames"].get<size_t>(), d.frameCount());
  // Six fixed files (scenario, rig, frames, ground truth, odometry, renderer), nine per frame.
  EXPECT_EQ(m["files"].size(), 7 + d.frameCount() * 9);
  EXPECT_EQ(m["renderer"].get<std::string>(), "embree");
  for (const auto& [rel, sum] : m["files"].items()) EXPECT_EQ(sha256File((dir_ / "a" / rel).string()), sum.get<std::string>()) << rel;
  // A missing image is an error naming it.
  fs::remove(dir_ / "a" / "cameras" / "rear" / "rgb" / "000001.png");
  try {
    d.rgb("rear", 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("rear/rgb/000001.png"), std::string::npos);
  }
  // frame() decodes a frame's images side by side: the same images as one by one, a missing
  // camera image left empty (the tracker goes on), and a corrupt label image an error naming it.
  const SequenceFrame f0 = d.frame(0);
  ASSERT_EQ(f0.rgb.size(), 4u);
  for (size_t c = 0; c < 4; ++c) {
    const std::string& name = d.rig().cameras[c].name;
    EXPECT_EQ(cv::norm(f0.rgb[c], d.rgb(name, 0), cv::NORM_INF), 0.0) << name;
    EXPECT_EQ(cv::norm(f0.label[c], d.label(name, 0), cv::NORM_INF), 0.0) << name;
  }
  EXPECT_EQ(cv::norm(f0.free_space, d.freeSpace(0), cv::NORM_INF), 0.0);
  const SequenceFrame f1 = d.frame(1);
  size_t empty = 0;
  for (const cv::Mat& m : f1.rgb) empty += m.empty();
  EXPECT_EQ(empty, 1u);
  writeFileAtomic((dir_ / "a" / "cameras" / "left" / "label" / "000001.png").string(), "not a png");
  try {
    d.frame(1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("left/label/000001.png"), std::string::npos);
  }
}

// The EuRoC export of a dataset whose RGB is JPEG: every frame as a PNG of the same pixels
// (what the dataset reader decodes), its timestamp in data.csv, and the calibration files.
TEST_F(DatasetWriterTest, EurocExportWritesEveryFrameAsPngWithItsCalibration) {
  const Scenario s = parseScenario(tinyScenario(1.0) + "output: {rgb_format: jpg}\n", "tiny.yaml", "");
  WriterOptions o = smallImages();
  ASSERT_TRUE(writeDataset(s, (dir_ / "jpg").string(), o).complete);
  const DatasetReader d((dir_ / "jpg").string());
  ASSERT_GT(d.frameCount(), 3u);
  const EurocExportReport report = exportEuroc(d, "left", (dir_ / "euroc").string());
  EXPECT_EQ(report.frames, d.frameCount());
  EXPECT_TRUE(report.fitted);  // the rig's radial_poly lens, as Kannala-Brandt
  EXPECT_LT(report.fit_rms_px, 1.0);
  const fs::path cam0 = dir_ / "euroc" / "mav0" / "cam0";
  const std::string csv = readFile((cam0 / "data.csv").string());
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), d.frameCount() + 1);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(cam0 / "data")) {
    ASSERT_EQ(e.path().extension(), ".png");
    ++pngs;
  }
  EXPECT_EQ(pngs, d.frameCount());
  // Frame 2's file is named by its timestamp in nanoseconds; its pixels are the JPEG's.
  std::istringstream lines(csv);
  std::string line;
  for (int i = 0; i <= 3; ++i) std::getline(lines, line);  // the header, frames 0, 1, 2
  const std::string name = line.substr(line.find(',') + 1);
  const cv::Mat exported = cv::imread((cam0 / "data" / name).string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(exported.empty()) << name;
  EXPECT_EQ(cv::norm(exported, d.rgb("left", 2), cv::NORM_INF), 0.0);
  for (const char* f : {"mav0/cam0/sensor.yaml", "camchain.yaml", "groundtruth.tum",
                        "mav0/state_groundtruth_estimate0/data.csv", "groundtruth_camera.tum", "orbslam3.yaml",
                        "timestamps.txt", "mask.png"})
    EXPECT_TRUE(fs::exists(dir_ / "euroc" / f)) << f;
  // Times from the epoch, in ns in the image names and seconds in the TUM files.
  const long long epoch = EurocExportOptions{}.epoch_ns;
  EXPECT_EQ(std::stoll(name.substr(0, name.find('.'))), epoch + std::llround(d.timestamp(2) * 1e9));
  const Trajectory gt = readTum((dir_ / "euroc" / "groundtruth.tum").string());
  const Trajectory gt_cam = readTum((dir_ / "euroc" / "groundtruth_camera.tum").string());
  ASSERT_EQ(gt.size(), gt_cam.size());
  EXPECT_NEAR(gt[0].timestamp, 1.6e9 + d.groundTruth()[0].timestamp, 1e-6);
  // The camera's poses are the vehicle's composed with T_B_C.
  const Eigen::Isometry3d T_W_C = gt[3].T_W_B * d.rig().find("left")->T_B_C;
  EXPECT_LT((gt_cam[3].T_W_B.translation() - T_W_C.translation()).norm(), 1e-6);
  // ORB-SLAM3's settings: the fitted KB8 lens, the BGR order, the usable circle.
  const std::string orb = readFile((dir_ / "euroc" / "orbslam3.yaml").string());
  EXPECT_NE(orb.find("Camera.type: \"KannalaBrandt8\""), std::string::npos) << orb;
  EXPECT_NE(orb.find("Camera1.k4:"), std::string::npos) << orb;
  EXPECT_NE(orb.find("Camera.RGB: 0"), std::string::npos) << orb;
  EXPECT_GT(report.kb8_radius_px, 0.2 * d.rig().find("left")->model->width());
  const cv::Mat mask = cv::imread((dir_ / "euroc" / "mask.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(mask.at<uint8_t>(mask.rows / 2, mask.cols / 2), 255);
}

TEST_F(DatasetWriterTest, SplitRendersAreByteIdenticalAndAnotherDatasetIsRefused) {
  const Scenario s = parseScenario(tinyScenario(1.0), "tiny.yaml", "");
  WriterOptions o = smallImages();
  writeDataset(s, (dir_ / "whole").string(), o);
  o.end_frame = 7;
  WriterResult r = writeDataset(s, (dir_ / "split").string(), o);
  EXPECT_FALSE(r.complete);
  EXPECT_THROW(DatasetReader((dir_ / "split").string()), InputError);
  EXPECT_NO_THROW(DatasetReader((dir_ / "split").string(), true));
  o.first_frame = 7;
  o.end_frame = static_cast<size_t>(-1);
  o.threads = 1;
  r = writeDataset(s, (dir_ / "split").string(), o);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_TRUE(readTree(dir_ / "whole") == readTree(dir_ / "split"));
  // Another scenario into the same folder: refused, naming the differing file.
  const Scenario other = parseScenario(tinyScenario(1.5), "tiny.yaml", "");
  try {
    writeDataset(other, (dir_ / "split").string(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("scenario.yaml"), std::string::npos) << e.what();
  }
}

// A resume re-renders a kept frame whose image was cut short (a full disk, an interrupted copy):
// the file no longer ends with its PNG IEND chunk. The finished dataset equals an uninterrupted one.
TEST_F(DatasetWriterTest, ResumeReRendersAFrameCutShort) {
  const Scenario s = parseScenario(tinyScenario(1.0), "tiny.yaml", "");
  WriterOptions o = smallImages();
  writeDataset(s, (dir_ / "whole").string(), o);
  o.end_frame = 7;
  writeDataset(s, (dir_ / "cut").string(), o);
  // Frame 3's front image loses its last 100 bytes (still not empty).
  const fs::path victim = dir_ / "cut" / "cameras" / "front" / "rgb" / "000003.png";
  ASSERT_TRUE(fs::exists(victim)) << victim;
  fs::resize_file(victim, fs::file_size(victim) - 100);
  o.end_frame = static_cast<size_t>(-1);
  const WriterResult r = writeDataset(s, (dir_ / "cut").string(), o);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.skipped, 6u);  // frames 0-2 and 4-6 kept, 3 rendered again with the rest
  EXPECT_TRUE(readTree(dir_ / "whole") == readTree(dir_ / "cut"));
}

// A dataset verifies against its manifest; a changed byte, a manifest with the wrong shape or a
// path that climbs out of the dataset is an error naming the file or the field.
TEST_F(DatasetWriterTest, VerifyChecksTheManifestAndEveryHash) {
  const Scenario s = parseScenario(tinyScenario(1.0), "tiny.yaml", "");
  WriterOptions o = smallImages();
  const std::string ds = (dir_ / "ds").string();
  const WriterResult r = writeDataset(s, ds, o);
  const DatasetVerification v = verifyDataset(ds);
  EXPECT_EQ(v.frames, r.frames);
  EXPECT_GT(v.files, 9u * r.frames);
  // One byte of one label image changed.
  const fs::path label = dir_ / "ds" / "cameras" / "left" / "label" / "000002.png";
  std::string bytes = readFile(label.string());
  bytes[bytes.size() / 2] ^= 0x20;
  writeFileAtomic(label.string(), bytes);
  try {
    verifyDataset(ds);
    ADD_FAILURE() << "a changed file verified";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("cameras/left/label/000002.png"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "sha256");
  }
  // A manifest of the wrong shape, or naming a file outside the dataset.
  const std::string manifest = (dir_ / "ds" / "manifest.json").string();
  nlohmann::json m = nlohmann::json::parse(readFile(manifest));
  for (const nlohmann::json& files : {nlohmann::json::array({1, 2, 3}), nlohmann::json{{"../escape.txt", std::string(64, 'a')}}}) {
    nlohmann::json bad = m;
    bad["files"] = files;
    writeFileAtomic(manifest, bad.dump());
    try {
      verifyDataset(ds);
      ADD_FAILURE() << "a bad manifest verified: " << files.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "files") << e.what();
    }
  }
}

// One writer at a time (an advisory lock naming the holder's pid, gone when the writer is done);
// a folder that holds another dataset is refused untouched; a resume after the scene file changed
// is refused, naming scene.sha256.
TEST_F(DatasetWriterTest, LockedFoldersForeignFoldersAndAChangedSceneAreRefused) {
  const std::string scene = (dir_ / "scene.glb").string();
  fs::create_directories(dir_);
  fs::copy_file("scenes/outdoor-lot.glb", scene);
  std::string text = tinyScenario(1.0);
  text.replace(text.find(fs::current_path().string() + "/scenes/outdoor-lot.glb"),
               (fs::current_path().string() + "/scenes/outdoor-lot.glb").size(), scene);
  const Scenario s = parseScenario(text, "tiny.yaml", "");
  WriterOptions o = smallImages();
  const std::string ds = (dir_ / "ds").string();
  o.end_frame = 3;
  writeDataset(s, ds, o);
  EXPECT_FALSE(fs::exists(dir_ / "ds" / ".vilivo-sim.lock"));  // released and removed
  {
    // Another writer holds the lock.
    const int fd = ::open((dir_ / "ds" / ".vilivo-sim.lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    ASSERT_EQ(::write(fd, "4242", 4), 4);
    try {
      writeDataset(s, ds, o);
      ADD_FAILURE() << "a locked folder was written";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("locked by pid 4242"), std::string::npos) << e.what();
    }
    ::close(fd);
    fs::remove(dir_ / "ds" / ".vilivo-sim.lock");
  }
  // Another scenario into the folder: refused, nothing in it changed.
  const auto before = readTree(dir_ / "ds");
  EXPECT_THROW(writeDataset(parseScenario(tinyScenario(1.5), "tiny.yaml", ""), ds, o), InputError);
  EXPECT_TRUE(readTree(dir_ / "ds") == before);
  // The scene file replaced by another scene before the resume.
  fs::copy_file("scenes/indoor-garage.glb", scene, fs::copy_options::overwrite_existing);
  o.end_frame = static_cast<size_t>(-1);
  try {
    writeDataset(s, ds, o);
    ADD_FAILURE() << "a resume with another scene went on";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("scene.sha256"), std::string::npos) << e.what();
  }
}

TEST(DatasetFiles, CsvRoundTripsAndSha256) {
  const std::vector<CanSample> can = {{0.0, 0.5, 0.01, -0.002}, {1.0 / 30, 0.51, 0.011, -0.001}};
  const auto back = parseOdometryCsv(formatOdometryCsv(can), "o.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[1].wheel_speed, 0.51, 1e-9);
  EXPECT_THROW(parseOdometryCsv("timestamp,wheel_speed,steering_angle,yaw_rate\n0,1,2\n", "o.csv"), InputError);
  EXPECT_THROW(parseFramesCsv("frame,timestamp\n0,0.0\n2,0.1\n", "f.csv"), InputError);
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace vilivo::sim
