// Trajectories in the TUM RGB-D format: one pose a line, `timestamp tx ty tz qx qy qz qw`, in
// seconds and metres; `#` starts a comment line. A pose is T_W_B, the body in the world.
#pragma once

#include <Eigen/Geometry>
#include <iosfwd>
#include <string>
#include <vector>

namespace vilivo {

struct StampedPose {
  double timestamp = 0.0;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

// Parses TUM text. `name` is used in errors (a file name). Throws InputError naming `name:line`
// for a line that does not hold eight finite numbers, a quaternion whose norm is not within 1 %
// of 1 (it is normalised otherwise), or a timestamp that goes backwards.
Trajectory parseTum(std::istream& in, const std::string& name);
Trajectory readTum(const std::string& path);

// Formats poses with nanosecond timestamps and 1e-9 precision.
std::string formatTum(const Trajectory& trajectory);
// Writes atomically (see file_io.h).
void writeTum(const std::string& path, const Trajectory& trajectory);

}  // namespace vilivo
