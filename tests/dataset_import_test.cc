// `vilivo dataset import`: a recording made from a small rendered dataset (its images renamed to
// capture times in nanoseconds, a second camera's captures 4 ms late, one capture missing, a CAN
// log with the yaw rate in deg/s and no steering column) becomes a dataset that `dataset verify`
// and `vilivo run` accept, with the onnx segmenter by default (issue 22).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/cli_run.h"
#include "vilivo/core/file_io.h"

namespace {

namespace fs = std::filesystem;
using cli_testing::runCli;

TEST(DatasetImport, ARecordingBecomesADatasetThatRunTakes) {
  const fs::path root = fs::path(::testing::TempDir()) / ("dataset_import_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path ds = root / "rendered", rec = root / "recording", out = root / "imported";
  ASSERT_EQ(runCli("sim tests/data/e2e/lot-10s.yaml --resolution 160x100 -o " + ds.string()).exit_code, 0);
  // The recording: images by capture time (ns from an epoch), rear 4 ms late, one left capture missing.
  std::vector<double> times;
  {
    std::stringstream in(vilivo::readFile((ds / "frames.csv").string()));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line) && times.size() < 40) times.push_back(std::stod(line.substr(line.find(',') + 1)));
  }
  ASSERT_GE(times.size(), 30u);
  const double epoch = 1.7e9;
  for (const char* cam : {"front", "rear", "left", "right"}) {
    fs::create_directories(rec / cam);
    for (size_t f = 0; f < times.size(); ++f) {
      if (std::string(cam) == "left" && f == 7) continue;
      const double t = epoch + times[f] + (std::string(cam) == "rear" ? 0.004 : 0.0);
      char name[64];
      std::snprintf(name, sizeof name, "%.0f.png", t * 1e9);
      char stem[32];
      std::snprintf(stem, sizeof stem, "%06zu", f);
      fs::copy_file(ds / "cameras" / cam / "rgb" / (std::string(stem) + ".png"), rec / cam / name);
    }
  }
  {
    std::stringstream in(vilivo::readFile((ds / "odometry.csv").string()));
    std::string line;
    std::getline(in, line);
    std::ofstream can(rec / "can.csv");
    can << "time,wheel_speed,yaw_rate_deg_s,gear\n";
    while (std::getline(in, line)) {
      double t, v, s, w;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &v, &s, &w), 4) << line;
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,D\n", epoch + t, v, w * 180.0 / M_PI);
      can << buf;
    }
  }
  const cli_testing::CliRun r = runCli("dataset import " + rec.string() + " --rig " + (ds / "calibration" / "rig.yaml").string() +
                                       " --can " + (rec / "can.csv").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(times.size() - 1) + " frames (1 dropped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("largest skew kept 4.0 ms"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("derived from the yaw rate"), std::string::npos) << r.output;
  const cli_testing::CliRun v = runCli("dataset verify " + out.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  const cli_testing::CliRun run = runCli("run " + out.string() + " --mode feature -o " + (root / "run").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("segmenter onnx"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(root / "run" / "trajectory.tum"));
  // A segmenter that needs labels is refused for it, naming the option.
  const cli_testing::CliRun noisy = runCli("run " + out.string() + " --segmenter noisy -o " + (root / "run2").string());
  EXPECT_EQ(noisy.exit_code, 2) << noisy.output;
  EXPECT_NE(noisy.output.find("--segmenter"), std::string::npos) << noisy.output;
  // Bad recordings: a CAN log without a speed column, images named otherwise.
  std::ofstream(rec / "bad.csv") << "time,speed\n0,1\n";
  const cli_testing::CliRun bad = runCli("dataset import " + rec.string() + " --rig " + (ds / "calibration" / "rig.yaml").string() +
                                         " --can " + (rec / "bad.csv").string() + " -o " + (root / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("wheel_speed"), std::string::npos) << bad.output;
  fs::copy_file(rec / "can.csv", rec / "front" / "snapshot.png");
  const cli_testing::CliRun named = runCli("dataset import " + rec.string() + " --rig " + (ds / "calibration" / "rig.yaml").string() +
                                           " --can " + (rec / "can.csv").string() + " -o " + (root / "bad2").string());
  EXPECT_EQ(named.exit_code, 2) << named.output;
  EXPECT_NE(named.output.find("snapshot.png"), std::string::npos) << named.output;
  fs::remove_all(root);
}

}  // namespace
