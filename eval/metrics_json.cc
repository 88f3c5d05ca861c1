#include "eval/metrics_json.h"

#include <cmath>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval {

namespace {

using nlohmann::json;

json statsJson(const ErrorStatistics& s) {
  if (s.num_samples == 0) return json{{"num_samples", 0}};
  return json{{"rmse", s.rmse}, {"mean", s.mean},  {"median", s.median},     {"std", s.std},
              {"min", s.min},   {"max", s.max},    {"num_samples", s.num_samples}};
}

const char* const kStats[] = {"rmse", "mean", "median", "std", "min", "max"};
const char* const kReQuantities[] = {"trans_m", "trans_perc", "rot_deg", "rot_deg_per_m",
                                     "yaw_deg", "gravity_deg"};

}  // namespace

json metricsToJson(const EvalResult& r, const MetricsJsonOptions& options) {
  json j;
  j["schema"] = kMetricsSchema;
  j["tool"] = "vilivo eval 0.1.0";
  j["inputs"] = {{"groundtruth", r.options.gt_name},
                 {"estimate", r.options.est_name},
                 {"num_groundtruth_poses", r.num_gt},
                 {"num_estimate_poses", r.num_est},
                 {"num_matches", r.matches.size()},
                 {"max_time_difference_s", r.options.max_time_difference},
                 {"time_offset_s", r.options.time_offset}};
  j["groundtruth_length_m"] = r.gt_length;
  j["matched_groundtruth_length_m"] = r.matched_gt_length;
  const Alignment& a = r.alignment.alignment;
  json rot = json::array();
  for (int row = 0; row < 3; ++row) rot.push_back({a.R(row, 0), a.R(row, 1), a.R(row, 2)});
  j["alignment"] = {{"type", toString(r.options.alignment)},
                    {"num_frames", r.options.align_frames},
                    {"frames_used", r.alignment.frames_used},
                    {"scale", a.scale},
                    {"rotation", rot},
                    {"translation", {a.t.x(), a.t.y(), a.t.z()}}};
  j["ate"] = {{"trans_m", statsJson(r.ate_trans)}, {"rot_deg", statsJson(r.ate_rot)}};
  json re = json::array();
  double sum_t = 0.0, sum_r = 0.0;
  int n_with = 0;
  for (const RelativeErrorAtLength& l : r.relative_errors) {
    json e = {{"label", l.label},
              {"length_m", l.samples.length},
              {"max_length_difference_m", l.samples.max_difference},
              {"num_segments", l.samples.size()},
              {"trans_m", statsJson(l.trans_m)},
              {"trans_perc", statsJson(l.trans_perc)},
              {"rot_deg", statsJson(l.rot_deg)},
              {"rot_deg_per_m", statsJson(l.rot_deg_per_m)},
              {"yaw_deg", statsJson(l.yaw_deg)},
              {"gravity_deg", statsJson(l.gravity_deg)}};
    e["percent"] = l.percent > 0 ? json(l.percent) : json(nullptr);
    re.push_back(e);
    if (l.samples.size() > 0) {
      sum_t += l.trans_perc.mean;
      sum_r += l.rot_deg_per_m.mean;
      ++n_with;
    }
  }
  j["relative_error"] = re;
  json summary = json::object();
  summary["re_num_lengths"] = n_with;
  if (n_with > 0) {
    summary["re_trans_perc_mean"] = sum_t / n_with;
    summary["re_rot_deg_per_m_mean"] = sum_r / n_with;
  }
  summary["ate_trans_m_rmse"] = r.ate_trans.rmse;
  summary["ate_rot_deg_rmse"] = r.ate_rot.rmse;
  j["summary"] = summary;
  j["warnings"] = r.warnings;
  if (options.samples) {
    json s;
    s["ate"] = {{"t", r.ate_timestamps}, {"trans_m", r.ate_trans_m}, {"rot_deg", r.ate_rot_deg}};
    json sre = json::array();
    for (const RelativeErrorAtLength& l : r.relative_errors) {
      std::vector<double> t0;
      t0.reserve(l.samples.size());
      for (std::size_t k : l.samples.start) t0.push_back(r.ate_timestamps[k]);
      sre.push_back({{"label", l.label},
                     {"start_t", t0},
                     {"trans_perc", l.samples.trans_perc},
                     {"rot_deg", l.samples.rot_deg}});
    }
    s["relative_error"] = sre;
    j["samples"] = s;
  }
  return j;
}

json readMetricsJson(const std::string& path) {
  json j;
  try {
    j = json::parse(readFile(path));
  } catch (const json::exception& e) {  // parse errors, and numbers beyond a double
    throw InputError(path, "", "a JSON metrics file", std::string("a parse error: ") + e.what());
  }
  if (!j.is_object() || !j.contains("schema") || j["schema"] != kMetricsSchema)
    throw InputError(path, "schema", std::string("\"") + kMetricsSchema + "\"",
                     j.is_object() && j.contains("schema") ? j["schema"].dump() : "no schema");
  return j;
}

std::map<std::string, double> flattenMetrics(const json& m) {
  std::map<std::string, double> out;
  auto addStats = [&](const std::string& prefix, const json& s) {
    if (!s.is_object()) return;
    for (const char* k : kStats)
      if (s.contains(k) && s[k].is_number()) out[prefix + "." + k] = s[k].get<double>();
  };
  if (m.contains("ate")) {
    addStats("ate.trans_m", m["ate"].value("trans_m", json()));
    addStats("ate.rot_deg", m["ate"].value("rot_deg", json()));
  }
  if (m.contains("relative_error") && m["relative_error"].is_array()) {
    for (const json& l : m["relative_error"]) {
      const std::string label = l.value("label", std::string("?"));
      for (const char* q : kReQuantities) addStats("re." + label + "." + q, l.value(q, json()));
    }
  }
  if (m.contains("summary") && m["summary"].is_object())
    for (const auto& [k, v] : m["summary"].items())
      if (v.is_number()) out["summary." + k] = v.get<double>();
  return out;
}

}  // namespace vilivo::eval
