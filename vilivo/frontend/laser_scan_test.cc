#include "vilivo/frontend/laser_scan.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "vilivo/core/error.h"

namespace vilivo {
namespace {

LaserScan sampleScan() {
  LaserScan s;
  s.timestamp = 12.345678;
  for (int i = 0; i < 360; ++i) {
    s.theta.push_back(-M_PI + (i + 0.5) * M_PI / 180 + 1e-4 * std::sin(i));
    const bool v = i % 7 != 0;
    s.valid.push_back(v);
    s.range.push_back(v ? 1.0 + 0.0123456789 * i : std::numeric_limits<double>::quiet_NaN());
  }
  s.odometry = Eigen::Vector3d(1.5, -2.25, 0.1);
  s.true_pose = Eigen::Vector3d(1.0 / 3.0, 2.0, -3.0);
  return s;
}

// Bit-exact round trip of every ray, the poses present (estimate absent stays absent), the
// timestamp to the microsecond; invalid readings are JSON nulls.
TEST(LaserScanTest, CsmJsonRoundTrip) {
  const LaserScan s = sampleScan();
  const std::string text = toCsmJson(s);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["nrays"], 360);
  EXPECT_TRUE(j["readings"][0].is_null());
  EXPECT_EQ(j["valid"][0], 0);
  EXPECT_EQ(j["valid"][1], 1);
  EXPECT_EQ(j["min_theta"].get<double>(), s.theta.front());
  EXPECT_EQ(j["max_theta"].get<double>(), s.theta.back());
  EXPECT_TRUE(j["estimate"][0].is_null());
  EXPECT_EQ(j["timestamp"][0], 12);
  EXPECT_EQ(j["timestamp"][1], 345678);

  const LaserScan r = fromCsmJson(text, "scan.json");
  ASSERT_EQ(r.size(), s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(r.theta[i], s.theta[i]);
    EXPECT_EQ(r.valid[i], s.valid[i]);
    if (s.valid[i]) EXPECT_EQ(r.range[i], s.range[i]);
    else EXPECT_TRUE(std::isnan(r.range[i]));
  }
  ASSERT_TRUE(r.odometry && r.true_pose);
  EXPECT_FALSE(r.estimate);
  EXPECT_EQ(*r.odometry, *s.odometry);
  EXPECT_EQ(*r.true_pose, *s.true_pose);
  EXPECT_NEAR(r.timestamp, s.timestamp, 1e-9);
  EXPECT_EQ(r.point_B(5), s.point_B(5));
}

TEST(LaserScanTest, CsmLogRoundTrip) {
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("vilivo_laser_scan_test_" + std::to_string(::getpid()) + ".log")).string();
  std::vector<LaserScan> scans{sampleScan(), sampleScan()};
  scans[1].timestamp = 13.0;
  writeCsmLog(path, scans);
  const std::vector<LaserScan> r = readCsmLog(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].timestamp, 13.0);
  EXPECT_EQ(r[1].validCount(), scans[1].validCount());
  std::remove(path.c_str());
}

void expectError(const std::string& text, const std::string& field) {
  try {
    fromCsmJson(text, "scan.json");
    FAIL() << "accepted " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scan.json");
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(LaserScanTest, BadCsmJsonIsAnInputError) {
  expectError("{nrays: 3", "");
  expectError("[1, 2]", "");
  expectError(R"({"theta": [0], "readings": [1], "valid": [1]})", "nrays");
  expectError(R"({"nrays": 2, "theta": [0], "readings": [1, 2], "valid": [1, 1]})", "theta");
  expectError(R"({"nrays": 1, "theta": [0], "readings": [null], "valid": [1]})", "readings[0]");
  expectError(R"({"nrays": 1, "theta": [0], "readings": [-1], "valid": [1]})", "readings[0]");
  expectError(R"({"nrays": 1, "theta": ["a"], "readings": [1], "valid": [1]})", "theta[0]");
  expectError(R"({"nrays": 1, "theta": [0], "readings": [1], "valid": [1], "odometry": [1]})",
              "odometry");
  // Bearings out of order (a scan written clockwise) or repeated, and more rays than any LiDAR.
  expectError(R"({"nrays": 3, "theta": [0.2, 0.1, 0.0], "readings": [1, 1, 1], "valid": [1, 1, 1]})", "theta[1]");
  expectError(R"({"nrays": 2, "theta": [0.1, 0.1], "readings": [1, 1], "valid": [1, 1]})", "theta[1]");
  expectError(R"({"nrays": 2000000, "theta": [], "readings": [], "valid": []})", "nrays");
  // An invalid ray may carry any reading (CSM writes the raw value): it reads as NaN.
  const LaserScan s =
      fromCsmJson(R"({"nrays": 1, "theta": [0], "readings": [5], "valid": [0]})", "scan.json");
  EXPECT_TRUE(std::isnan(s.range[0]));
}

TEST(LaserScanTest, CompareScans) {
  LaserScan a = sampleScan(), b = sampleScan();
  for (size_t i = 0; i < b.size(); ++i) b.range[i] += 0.01 * (i % 3);
  b.valid[1] = 0;
  a.valid[0] = 1;
  a.range[0] = 2.0;
  const ScanComparison c = compareScans(a, b);
  EXPECT_EQ(c.only_scan, 2u);  // rays 0 and 1
  EXPECT_EQ(c.only_reference, 0u);
  EXPECT_NEAR(c.median_abs_error, 0.01, 1e-12);
  EXPECT_NEAR(c.p90_abs_error, 0.02, 1e-12);
}

}  // namespace
}  // namespace vilivo
