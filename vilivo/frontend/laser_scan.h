// A planar range scan in the vehicle base frame B, as the virtual LiDAR makes it, and its
// exchange format: the JSON `laser_data` of Censi's CSM (Canonical Scan Matcher), so that scans
// can be fed to CSM itself (sm0, sm2, log2pdf, ...) or to other tools.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vilivo {

struct LaserScan {
  double timestamp = 0.0;  // seconds
  // The scan's origin in B (the point the ranges are measured from), metres. CSM has no field
  // for it; written scans assume the origin of B (the default) unless the reader is told.
  Eigen::Vector2d origin_B = Eigen::Vector2d::Zero();
  // Per ray: bearing about origin_B in B (radians, from +x towards +y), range (metres, NaN when
  // invalid) and validity. The virtual LiDAR gives a valid ray the exact bearing of the point it
  // keeps (inside its bin), an invalid one the centre of its bin, so theta is increasing.
  std::vector<double> theta;
  std::vector<double> range;
  std::vector<uint8_t> valid;
  // Poses (x, y, theta) that CSM carries with a scan; absent ones are written as nulls.
  std::optional<Eigen::Vector3d> odometry, estimate, true_pose;

  size_t size() const { return theta.size(); }
  size_t validCount() const;
  // The point of ray i in B (valid rays only).
  Eigen::Vector2d point_B(size_t i) const;
  // All valid points in B, in ray order.
  std::vector<Eigen::Vector2d> points_B() const;
};

// CSM's laser_data as one JSON object (one line): nrays, min_theta, max_theta, theta[],
// readings[] (null where invalid), valid[] (0/1), odometry/estimate/true_pose ([x, y, theta] or
// [null, null, null]), timestamp ([seconds, microseconds], as CSM writes it).
std::string toCsmJson(const LaserScan& scan);
// Parses one laser_data object. Throws InputError(where, field, ...) for malformed JSON, a
// missing nrays/theta/readings/valid, arrays of the wrong length, or a valid ray without a finite
// non-negative reading. `origin_B` is not in the format: the scan gets the default.
LaserScan fromCsmJson(const std::string& json_text, const std::string& where);
// fromCsmJson refuses more rays than this (InputError naming nrays).
inline constexpr size_t kMaxCsmRays = 100000;

// A log of scans, one JSON object a line (the form CSM's tools read and write).
void writeCsmLog(const std::string& path, const std::vector<LaserScan>& scans);  // atomic
std::vector<LaserScan> readCsmLog(const std::string& path);

// The range error of a scan against a reference with the same rays.
struct ScanComparison {
  size_t both_valid = 0;      // rays valid in both
  size_t only_scan = 0;       // valid in the scan only
  size_t only_reference = 0;  // valid in the reference only
  double median_abs_error = 0.0;  // metres, over rays valid in both (0 when none)
  double mean_abs_error = 0.0;
  double p90_abs_error = 0.0;
};
ScanComparison compareScans(const LaserScan& scan, const LaserScan& reference);

}  // namespace vilivo
