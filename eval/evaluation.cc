#include "eval/evaluation.h"

#include <cmath>
#include <cstdio>

#include "eval/ate.h"
#include "vilivo/core/error.h"
#include "vilivo/core/se3.h"

namespace vilivo::eval {

namespace {

void validate(const Trajectory& t, const std::string& name) {
  if (t.empty()) throw InputError(name, "poses", "a TUM trajectory with at least two poses", "no poses");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::string where = "pose " + std::to_string(i + 1);
    if (!std::isfinite(t[i].timestamp) || !allFinite(t[i].T_W_B))
      throw InputError(name, where, "finite numbers", "NaN or infinity");
    const Eigen::Matrix3d& R = t[i].T_W_B.linear();
    const double dev = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
    if (dev > 1e-6 || R.determinant() < 0)
      throw InputError(name, where, "a rotation (orthonormal, determinant +1)",
                       "deviation " + std::to_string(dev));
    if (i > 0 && t[i].timestamp < t[i - 1].timestamp)
      throw InputError(name, where, "timestamps that do not decrease");
  }
}

std::string lengthLabel(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%gm", metres);
  return buf;
}

std::string percentLabel(double p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g%%", p);
  return buf;
}

}  // namespace

EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options) {
  validate(gt, options.gt_name);
  validate(est, options.est_name);
  for (double l : options.lengths)
    if (!(l > 0.0) || !std::isfinite(l))
      throw InputError("", "--lengths", "positive segment lengths in metres", std::to_string(l));
  if (options.lengths.empty()) {
    if (options.percents.empty())
      throw InputError("", "--percent", "at least one percentage", "none");
    for (double p : options.percents)
      if (!(p > 0.0 && p <= 100.0))
        throw InputError("", "--percent", "percentages in (0, 100]", std::to_string(p));
  }
  if (!(options.max_time_difference > 0.0))
    throw InputError("", "--max-time-diff", "a positive time in seconds",
                     std::to_string(options.max_time_difference));

  EvalResult r;
  r.options = options;
  r.num_gt = gt.size();
  r.num_est = est.size();
  r.matches = associate(est, gt, options.max_time_difference, options.time_offset);
  char range[256];
  std::snprintf(range, sizeof range, "estimate %.3f..%.3f s, ground truth %.3f..%.3f s",
                est.front().timestamp, est.back().timestamp, gt.front().timestamp,
                gt.back().timestamp);
  if (r.matches.empty())
    throw InputError(options.est_name, "timestamps",
                     "poses within " + std::to_string(options.max_time_difference) +
                         " s of a ground-truth pose",
                     std::string("no association (") + range + ")");
  if (r.matches.size() < 2)
    throw InputError(options.est_name, "timestamps", "at least two poses matched to the ground truth",
                     std::string("1 match (") + range + ")");
  if (r.matches.size() * 2 < est.size()) {
    r.warnings.push_back("only " + std::to_string(r.matches.size()) + " of " +
                         std::to_string(est.size()) + " estimated poses matched a ground-truth pose");
  }

  std::vector<Eigen::Isometry3d> g, e;
  g.reserve(r.matches.size());
  e.reserve(r.matches.size());
  for (const Match& m : r.matches) {
    g.push_back(gt[m.gt].T_W_B);
    e.push_back(est[m.est].T_W_B);
    r.ate_timestamps.push_back(est[m.est].timestamp);
  }
  {
    std::vector<Eigen::Isometry3d> all;
    all.reserve(gt.size());
    for (const StampedPose& p : gt) all.push_back(p.T_W_B);
    r.gt_length = distancesAlongPath(all).back();
  }
  const std::vector<double> distances = distancesAlongPath(g);
  r.matched_gt_length = distances.back();

  r.alignment = alignTrajectory(e, g, options.alignment, options.align_frames);
  if (!r.alignment.warning.empty()) r.warnings.push_back(r.alignment.warning);

  const AbsoluteErrorSamples ate = absoluteError(g, e, r.alignment.alignment);
  r.ate_trans_m = ate.trans_m;
  r.ate_rot_deg = ate.rot_deg;
  r.ate_trans = computeStatistics(ate.trans_m);
  r.ate_rot = computeStatistics(ate.rot_deg);

  std::vector<double> lengths = options.lengths;
  std::vector<double> percents(lengths.size(), -1.0);
  if (lengths.empty()) {
    if (!(r.gt_length > 0.0))
      r.warnings.push_back("the ground truth does not move (path length 0): no relative error");
    else {
      lengths = lengthsFromPercents(r.gt_length, options.percents);
      percents = options.percents;
    }
  }
  const double scale = options.alignment == AlignmentType::kSim3 ? r.alignment.alignment.scale : 1.0;
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    RelativeErrorAtLength re;
    re.percent = percents[k];
    re.label = percents[k] > 0 ? percentLabel(percents[k]) : lengthLabel(lengths[k]);
    if (!(lengths[k] > 0.0)) {
      r.warnings.push_back("relative error " + re.label + ": the length truncates to 0 m");
      re.samples.length = lengths[k];
      r.relative_errors.push_back(std::move(re));
      continue;
    }
    re.samples = relativeError(g, e, distances, lengths[k], scale, r.alignment.alignment.R);
    if (re.samples.size() == 0) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "relative error %s (%.2f m): fewer than two segments (the matched ground "
                    "truth is %.2f m long); no statistics",
                    re.label.c_str(), lengths[k], r.matched_gt_length);
      r.warnings.push_back(msg);
    }
    re.trans_m = computeStatistics(re.samples.trans_m);
    re.trans_perc = computeStatistics(re.samples.trans_perc);
    re.rot_deg = computeStatistics(re.samples.rot_deg);
    re.rot_deg_per_m = computeStatistics(re.samples.rot_deg_per_m);
    re.yaw_deg = computeStatistics(re.samples.yaw_deg);
    re.gravity_deg = computeStatistics(re.samples.gravity_deg);
    r.relative_errors.push_back(std::move(re));
  }
  return r;
}

}  // namespace vilivo::eval
