#include "vilivo/core/tum.h"

#include <cmath>
#include <cstdio>
#include <istream>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/se3.h"

namespace vilivo {

Trajectory parseTum(std::istream& in, const std::string& name) {
  Trajectory out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream ls(line);
    double v[8];
    int n = 0;
    std::string tok;
    const std::string where = name + ":" + std::to_string(line_no);
    while (ls >> tok) {
      if (n == 8) throw InputError(where, "pose", "8 numbers (timestamp tx ty tz qx qy qz qw)",
                                   "more than 8 fields");
      char* end = nullptr;
      v[n] = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0')
        throw InputError(where, "field " + std::to_string(n + 1), "a number", "'" + tok + "'");
      if (!std::isfinite(v[n]))
        throw InputError(where, "field " + std::to_string(n + 1), "a finite number", tok);
      ++n;
    }
    if (n != 8)
      throw InputError(where, "pose", "8 numbers (timestamp tx ty tz qx qy qz qw)",
                       std::to_string(n) + " fields");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 0.01)
      throw InputError(where, "quaternion", "a unit quaternion (norm within 1 % of 1)",
                       "norm " + std::to_string(norm));
    if (!out.empty() && v[0] < out.back().timestamp)
      throw InputError(where, "timestamp", "timestamps that do not decrease",
                       std::to_string(v[0]) + " after " + std::to_string(out.back().timestamp));
    StampedPose p;
    p.timestamp = v[0];
    p.T_W_B = makeIsometry(q, Eigen::Vector3d(v[1], v[2], v[3]));
    out.push_back(p);
  }
  return out;
}

Trajectory readTum(const std::string& path) {
  std::istringstream in(readFile(path));
  return parseTum(in, path);
}

std::string formatTum(const Trajectory& trajectory) {
  std::string out;
  out.reserve(trajectory.size() * 96);
  char buf[256];
  for (const StampedPose& p : trajectory) {
    const Eigen::Quaterniond q(p.T_W_B.linear());
    const Eigen::Vector3d& t = p.T_W_B.translation();
    std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.timestamp, t.x(),
                  t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out += buf;
  }
  return out;
}

void writeTum(const std::string& path, const Trajectory& trajectory) {
  writeFileAtomic(path, formatTum(trajectory));
}

}  // namespace vilivo
