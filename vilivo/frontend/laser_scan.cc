#include "vilivo/frontend/laser_scan.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo {

using nlohmann::json;

size_t LaserScan::validCount() const {
  return static_cast<size_t>(std::count(valid.begin(), valid.end(), 1));
}

Eigen::Vector2d LaserScan::point_B(size_t i) const {
  return origin_B + range[i] * Eigen::Vector2d(std::cos(theta[i]), std::sin(theta[i]));
}

std::vector<Eigen::Vector2d> LaserScan::points_B() const {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < size(); ++i)
    if (valid[i]) out.push_back(point_B(i));
  return out;
}

namespace {

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json pose(const std::optional<Eigen::Vector3d>& p) {
  if (!p) return json::array({nullptr, nullptr, nullptr});
  return json::array({numberOrNull(p->x()), numberOrNull(p->y()), numberOrNull(p->z())});
}

std::optional<Eigen::Vector3d> readPose(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  const json& a = j[key];
  if (!a.is_array() || a.size() != 3)
    throw InputError(where, key, "an array of 3 numbers or nulls [x, y, theta]", a.dump());
  if (a[0].is_null() && a[1].is_null() && a[2].is_null()) return std::nullopt;
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    if (!a[i].is_number()) throw InputError(where, key, "numbers [x, y, theta]", a.dump());
    p[i] = a[i].get<double>();
  }
  return p;
}

const json& requireArray(const json& j, const char* key, size_t n, const std::string& where) {
  if (!j.contains(key)) throw InputError(where, key, "an array of nrays values", "nothing");
  const json& a = j[key];
  if (!a.is_array() || a.size() != n)
    throw InputError(where, key, "an array of nrays = " + std::to_string(n) + " values",
                     a.is_array() ? std::to_string(a.size()) + " values" : a.type_name());
  return a;
}

}  // namespace

std::string toCsmJson(const LaserScan& scan) {
  const size_t n = scan.size();
  VILIVO_CHECK(scan.range.size() == n && scan.valid.size() == n);
  json j;
  j["nrays"] = n;
  j["min_theta"] = n ? scan.theta.front() : 0.0;
  j["max_theta"] = n ? scan.theta.back() : 0.0;
  j["odometry"] = pose(scan.odometry);
  j["estimate"] = pose(scan.estimate);
  j["true_pose"] = pose(scan.true_pose);
  json theta = json::array(), readings = json::array(), valid = json::array();
  for (size_t i = 0; i < n; ++i) {
    theta.push_back(scan.theta[i]);
    readings.push_back(scan.valid[i] ? numberOrNull(scan.range[i]) : json(nullptr));
    valid.push_back(scan.valid[i] ? 1 : 0);
  }
  j["theta"] = std::move(theta);
  j["readings"] = std::move(readings);
  j["valid"] = std::move(valid);
  int64_t sec = static_cast<int64_t>(std::floor(scan.timestamp));
  int64_t usec = std::llround((scan.timestamp - static_cast<double>(sec)) * 1e6);
  if (usec >= 1000000) {
    ++sec;
    usec -= 1000000;
  }
  j["timestamp"] = json::array({sec, usec});
  return j.dump();
}

LaserScan fromCsmJson(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and numbers beyond a double (out_of_range)
    throw InputError(where, "", "a JSON laser_data object", e.what());
  }
  if (!j.is_object()) throw InputError(where, "", "a JSON laser_data object", j.type_name());
  if (!j.contains("nrays") || !j["nrays"].is_number_integer() || j["nrays"].get<int64_t>() < 0)
    throw InputError(where, "nrays", "a non-negative integer",
                     j.contains("nrays") ? j["nrays"].dump() : "nothing");
  const size_t n = j["nrays"].get<size_t>();
  // The matcher's work grows with the rays; a LiDAR has a few thousand.
  if (n > kMaxCsmRays)
    throw InputError(where, "nrays", "at most " + std::to_string(kMaxCsmRays) + " rays", std::to_string(n));
  const json& theta = requireArray(j, "theta", n, where);
  const json& readings = requireArray(j, "readings", n, where);
  const json& valid = requireArray(j, "valid", n, where);
  LaserScan s;
  s.theta.resize(n);
  s.range.assign(n, std::numeric_limits<double>::quiet_NaN());
  s.valid.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (!theta[i].is_number())
      throw InputError(where, "theta" + at, "a number", theta[i].dump());
    s.theta[i] = theta[i].get<double>();
    // The matcher finds neighbours by bearing: the rays come in increasing order, as CSM's do.
    if (!std::isfinite(s.theta[i]) || (i > 0 && !(s.theta[i] > s.theta[i - 1])))
      throw InputError(where, "theta" + at, "finite bearings in increasing order", theta[i].dump());
    if (!valid[i].is_number_integer() && !valid[i].is_boolean())
      throw InputError(where, "valid" + at, "0 or 1", valid[i].dump());
    const bool v = valid[i].is_boolean() ? valid[i].get<bool>() : valid[i].get<int64_t>() != 0;
    if (readings[i].is_number()) s.range[i] = readings[i].get<double>();
    else if (!readings[i].is_null())
      throw InputError(where, "readings" + at, "a number or null", readings[i].dump());
    if (v) {
      if (!std::isfinite(s.range[i]) || s.range[i] < 0.0)
        throw InputError(where, "readings" + at, "a finite range >= 0 for a valid ray",
                         readings[i].dump());
      s.valid[i] = 1;
    } else {
      s.range[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  s.odometry = readPose(j, "odometry", where);
  s.estimate = readPose(j, "estimate", where);
  s.true_pose = readPose(j, "true_pose", where);
  if (j.contains("timestamp")) {
    const json& t = j["timestamp"];
    if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
      throw InputError(where, "timestamp", "[seconds, microseconds]", t.dump());
    s.timestamp = t[0].get<double>() + 1e-6 * t[1].get<double>();
  }
  return s;
}

void writeCsmLog(const std::string& path, const std::vector<LaserScan>& scans) {
  std::string out;
  for (const LaserScan& s : scans) out += toCsmJson(s) + "\n";
  writeFileAtomic(path, out);
}

std::vector<LaserScan> readCsmLog(const std::string& path) {
  std::istringstream in(readFile(path));
  std::vector<LaserScan> scans;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    scans.push_back(fromCsmJson(line, path + ":" + std::to_string(line_no)));
  }
  return scans;
}

ScanComparison compareScans(const LaserScan& scan, const LaserScan& reference) {
  VILIVO_CHECK(scan.size() == reference.size());
  ScanComparison c;
  std::vector<double> err;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (scan.valid[i] && reference.valid[i]) {
      err.push_back(std::abs(scan.range[i] - reference.range[i]));
    } else if (scan.valid[i]) {
      ++c.only_scan;
    } else if (reference.valid[i]) {
      ++c.only_reference;
    }
  }
  c.both_valid = err.size();
  if (err.empty()) return c;
  std::sort(err.begin(), err.end());
  const auto quantile = [&](double q) {
    const double pos = q * (err.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(lo + 1, err.size() - 1);
    return err[lo] + (pos - lo) * (err[hi] - err[lo]);
  };
  c.median_abs_error = quantile(0.5);
  c.p90_abs_error = quantile(0.9);
  double sum = 0.0;
  for (double e : err) sum += e;
  c.mean_abs_error = sum / err.size();
  return c;
}

}  // namespace vilivo
