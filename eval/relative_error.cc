#include "eval/relative_error.h"

#include <algorithm>
#include <cmath>

#include "vilivo/core/error.h"
#include "vilivo/core/se3.h"

namespace vilivo::eval {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}

std::vector<double> distancesAlongPath(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> d;
  d.reserve(poses.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) acc += (poses[i].translation() - poses[i - 1].translation()).norm();
    d.push_back(acc);
  }
  return d;
}

double truncateDecimals(double value, int decimals) {
  const double factor = std::pow(10.0, decimals);
  return std::trunc(value * factor) / factor;
}

std::vector<double> lengthsFromPercents(double path_length, const std::vector<double>& percents) {
  std::vector<double> out;
  out.reserve(percents.size());
  for (double p : percents) out.push_back(truncateDecimals(p / 100.0 * path_length, 2));
  return out;
}

std::vector<long> segmentEnds(const std::vector<double>& distances, double length,
                              double max_difference) {
  const std::size_t n = distances.size();
  std::vector<long> ends(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const double target = distances[i] + length;
    const auto first = distances.begin() + long(i);
    // The first pose at or beyond the target, and the first pose holding the largest distance
    // below it (among equal distances the lowest index wins, as in rpg's strict-less scan).
    const auto above = std::lower_bound(first, distances.end(), target);
    long best = -1;
    double best_err = max_difference;
    if (above != first) {
      const double below_value = *(above - 1);
      const auto below = std::lower_bound(first, above, below_value);
      const double err = std::abs(below_value - target);
      if (err < best_err) {
        best_err = err;
        best = long(below - distances.begin());
      }
    }
    if (above != distances.end()) {
      const double err = std::abs(*above - target);
      if (err < best_err) {
        best_err = err;
        best = long(above - distances.begin());
      }
    }
    ends[i] = best;
  }
  return ends;
}

RelativeErrorSamples relativeError(const std::vector<Eigen::Isometry3d>& gt,
                                   const std::vector<Eigen::Isometry3d>& est,
                                   const std::vector<double>& distances, double length,
                                   double scale, const Eigen::Matrix3d& R_align) {
  VILIVO_CHECK(gt.size() == est.size() && gt.size() == distances.size());
  VILIVO_CHECK(length > 0.0);
  RelativeErrorSamples r;
  r.length = length;
  r.max_difference = kMaxLengthDifferenceFraction * length;
  const std::vector<long> ends = segmentEnds(distances, length, r.max_difference);
  std::size_t count = 0;
  for (long e : ends) count += e >= 0;
  if (count < 2) return r;  // rpg: "Too few samples! Will not compute."
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (ends[i] < 0) continue;
    const std::size_t j = std::size_t(ends[i]);
    const Eigen::Isometry3d G = gt[i].inverse() * gt[j];
    Eigen::Isometry3d P = est[i].inverse() * est[j];
    P.translation() *= scale;
    const Eigen::Isometry3d E = G.inverse() * P;
    // E expressed in the (aligned) estimate's world: conjugate by the end pose's rotation.
    const Eigen::Matrix3d R_w = R_align * est[j].linear();
    const Eigen::Matrix3d R_E_w = R_w * E.linear() * R_w.transpose();
    const double t_err = E.translation().norm();
    const double rot = rotationAngle(E.linear()) * kRadToDeg;
    // z-y-x Euler angles of R_E_w = Rz(yaw) Ry(pitch) Rx(roll).
    const double yaw = std::atan2(R_E_w(1, 0), R_E_w(0, 0));
    const double pitch = std::atan2(-R_E_w(2, 0), std::hypot(R_E_w(0, 0), R_E_w(1, 0)));
    const double roll = std::atan2(R_E_w(2, 1), R_E_w(2, 2));
    r.start.push_back(i);
    r.end.push_back(j);
    r.trans_m.push_back(t_err);
    r.trans_perc.push_back(t_err / length * 100.0);
    r.rot_deg.push_back(rot);
    r.rot_deg_per_m.push_back(rot / length);
    r.yaw_deg.push_back(std::abs(yaw) * kRadToDeg);
    r.gravity_deg.push_back(std::hypot(pitch, roll) * kRadToDeg);
  }
  return r;
}

}  // namespace vilivo::eval
