// Test helpers of the eval tests: trajectories built from closed-form definitions.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "vilivo/core/tum.h"

namespace vilivo::eval::testing {

// A non-degenerate 3D path (not planar, not collinear) with orientations that turn in all three
// axes: n poses, dt seconds apart, starting at t0.
inline Trajectory wiggle(int n, double dt = 0.1, double t0 = 100.0) {
  Trajectory out;
  for (int i = 0; i < n; ++i) {
    const double s = i * 0.1;
    StampedPose p;
    p.timestamp = t0 + i * dt;
    p.T_W_B.translation() = Eigen::Vector3d(s, 2.0 * std::sin(0.5 * s), 0.3 * std::sin(0.31 * s));
    p.T_W_B.linear() = (Eigen::AngleAxisd(std::cos(0.5 * s), Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(0.05 * std::sin(0.7 * s), Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(0.04 * std::cos(0.9 * s), Eigen::Vector3d::UnitX()))
                           .toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

// The similarity x -> s R x + t applied to every pose (rotation R R_i).
inline Trajectory transformed(const Trajectory& in, double s, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& t) {
  Trajectory out = in;
  for (StampedPose& p : out) {
    p.T_W_B.translation() = s * (R * p.T_W_B.translation()) + t;
    p.T_W_B.linear() = R * p.T_W_B.linear();
  }
  return out;
}

inline Eigen::Matrix3d someRotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A fresh empty folder under the system temp folder.
inline std::filesystem::path freshDir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("vilivo-eval-test-" + name + "-" + std::to_string(std::random_device{}()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace vilivo::eval::testing

#include <fstream>

#include "eval/evaluation.h"
#include "eval/metrics_json.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval::testing {

// A valid 1 x 1 PNG, for inspection images.
inline std::string tinyPng() {
  static const unsigned char k[] = {
      137, 80, 78, 71, 13, 10, 26, 10, 0, 0, 0, 13, 73, 72, 68, 82, 0, 0, 0, 1, 0, 0, 0, 1, 8, 6, 0, 0,
      0, 31, 21, 196, 137, 0, 0, 0, 13, 73, 68, 65, 84, 120, 218, 99, 252, 207, 192, 240, 31, 0, 5, 5,
      2, 0, 95, 200, 241, 210, 0, 0, 0, 0, 73, 69, 78, 68, 174, 66, 96, 130};
  return std::string(reinterpret_cast<const char*>(k), sizeof k);
}

// One run folder root/scenario/mode/run_id with run.json, groundtruth.tum, trajectory.tum (the
// ground truth with a lateral drift of `drift` metres a pose), metrics.json (unless
// write_metrics is false) and optionally an inspection image.
inline std::filesystem::path makeRun(const std::filesystem::path& root, const std::string& scenario,
                                     const std::string& mode, const std::string& run_id,
                                     const std::string& commit, const std::string& time,
                                     double drift, bool write_metrics = true,
                                     bool inspect = false) {
  const auto dir = root / scenario / mode / run_id;
  std::filesystem::create_directories(dir);
  const Trajectory gt = wiggle(300);
  Trajectory est = gt;
  for (std::size_t k = 0; k < est.size(); ++k) est[k].T_W_B.translation().y() += drift * double(k);
  writeTum((dir / "groundtruth.tum").string(), gt);
  writeTum((dir / "trajectory.tum").string(), est);
  writeFileAtomic((dir / "run.json").string(),
                  "{\"commit\": \"" + commit + "\", \"time\": \"" + time + "\"}\n");
  if (write_metrics) {
    EvalOptions o;
    o.gt_name = (dir / "groundtruth.tum").string();
    o.est_name = (dir / "trajectory.tum").string();
    writeFileAtomic((dir / "metrics.json").string(), metricsToJson(evaluate(gt, est, o)).dump());
  }
  if (inspect) {
    std::filesystem::create_directories(dir / "inspect");
    writeFileAtomic((dir / "inspect" / "bev_0000.png").string(), tinyPng());
  }
  return dir;
}

}  // namespace vilivo::eval::testing
