#include "eval/regression.h"

#include <cmath>
#include <cstdio>

#include "eval/metrics_json.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval {

using nlohmann::json;

const std::vector<std::string>& defaultRegressionMetrics() {
  static const std::vector<std::string> k = {"summary.ate_trans_m_rmse", "summary.ate_rot_deg_rmse",
                                             "summary.re_trans_perc_mean",
                                             "summary.re_rot_deg_per_m_mean"};
  return k;
}

namespace {

Tolerance parseTolerance(const json& j, const std::string& name, const std::string& field,
                         Tolerance t) {
  if (j.is_number()) {
    t.relative = j.get<double>();
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if ((k != "relative" && k != "absolute") || !v.is_number())
        throw InputError(name, field + "." + k, "\"relative\" or \"absolute\" with a number");
      (k == "relative" ? t.relative : t.absolute) = v.get<double>();
    }
  } else {
    throw InputError(name, field, "a number (relative) or {\"relative\": r, \"absolute\": a}",
                     j.dump());
  }
  if (!(t.relative >= 0.0) || !(t.absolute >= 0.0))
    throw InputError(name, field, "non-negative tolerances", j.dump());
  return t;
}

}  // namespace

Baseline parseBaseline(const json& j, const std::string& name, const std::vector<std::string>& metrics) {
  if (!j.is_object() || !j.contains("schema"))
    throw InputError(name, "schema", std::string("\"") + kBaselineSchema + "\" or \"" + kMetricsSchema + "\"",
                     "no schema");
  Baseline b;
  if (j["schema"] == kMetricsSchema) {
    const MetricValues all = flattenMetrics(j);
    MetricValues& e = b.entries[""];
    for (const std::string& k : metrics.empty() ? defaultRegressionMetrics() : metrics) {
      const auto it = all.find(k);
      if (it == all.end())
        throw InputError(name, k, "the metric in the baseline metrics file", "absent");
      e[k] = it->second;
    }
    return b;
  }
  if (j["schema"] != kBaselineSchema)
    throw InputError(name, "schema", std::string("\"") + kBaselineSchema + "\"", j["schema"].dump());
  if (j.contains("tolerance")) b.tolerance = parseTolerance(j["tolerance"], name, "tolerance", b.tolerance);
  if (j.contains("tolerances")) {
    if (!j["tolerances"].is_object()) throw InputError(name, "tolerances", "an object by metric name");
    for (const auto& [k, v] : j["tolerances"].items())
      b.per_metric[k] = parseTolerance(v, name, "tolerances." + k, b.tolerance);
  }
  if (!j.contains("entries") || !j["entries"].is_object())
    throw InputError(name, "entries", "an object of \"scenario/mode\": {metric: value}");
  for (const auto& [entry, values] : j["entries"].items()) {
    if (!values.is_object())
      throw InputError(name, "entries." + entry, "an object {metric: value}", values.dump());
    MetricValues& e = b.entries[entry];
    for (const auto& [k, v] : values.items()) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw InputError(name, "entries." + entry + "." + k, "a finite number", v.dump());
      e[k] = v.get<double>();
    }
  }
  return b;
}

Baseline loadBaseline(const std::string& path, const std::vector<std::string>& metrics) {
  json j;
  try {
    j = json::parse(readFile(path));
  } catch (const json::exception& e) {  // parse errors, and numbers beyond a double
    throw InputError(path, "", "a JSON baseline file", std::string("a parse error: ") + e.what());
  }
  return parseBaseline(j, path, metrics);
}

json baselineToJson(const Baseline& b) {
  json j;
  j["schema"] = kBaselineSchema;
  j["tolerance"] = {{"relative", b.tolerance.relative}, {"absolute", b.tolerance.absolute}};
  if (!b.per_metric.empty()) {
    json t = json::object();
    for (const auto& [k, v] : b.per_metric) t[k] = {{"relative", v.relative}, {"absolute", v.absolute}};
    j["tolerances"] = t;
  }
  json e = json::object();
  for (const auto& [k, v] : b.entries) e[k] = v;
  j["entries"] = e;
  return j;
}

std::vector<MetricCheck> checkAgainstBaseline(const Baseline& b, const std::string& entry,
                                              const MetricValues& values) {
  std::vector<MetricCheck> out;
  const auto it = b.entries.find(entry);
  if (it == b.entries.end()) return out;
  for (const auto& [metric, base] : it->second) {
    const auto tol_it = b.per_metric.find(metric);
    const Tolerance& tol = tol_it == b.per_metric.end() ? b.tolerance : tol_it->second;
    MetricCheck c;
    c.entry = entry;
    c.metric = metric;
    c.baseline = base;
    c.limit = base * (1.0 + tol.relative) + tol.absolute;
    const auto v = values.find(metric);
    if (v == values.end() || !std::isfinite(v->second)) {
      c.status = MetricCheck::Status::kMissing;
      c.value = std::nan("");
    } else {
      c.value = v->second;
      c.status = c.value > c.limit ? MetricCheck::Status::kRegressed : MetricCheck::Status::kPass;
    }
    out.push_back(c);
  }
  return out;
}

bool anyRegression(const std::vector<MetricCheck>& checks) {
  for (const MetricCheck& c : checks)
    if (c.status != MetricCheck::Status::kPass) return true;
  return false;
}

std::string formatChecks(const std::vector<MetricCheck>& checks) {
  std::string out;
  char buf[512];
  for (const MetricCheck& c : checks) {
    const char* status = c.status == MetricCheck::Status::kPass        ? "pass"
                         : c.status == MetricCheck::Status::kRegressed ? "REGRESSED"
                                                                       : "MISSING";
    std::snprintf(buf, sizeof buf, "%-9s %-30s %-34s value %-12.6g limit %-12.6g (baseline %.6g)\n",
                  status, c.entry.empty() ? "-" : c.entry.c_str(), c.metric.c_str(), c.value,
                  c.limit, c.baseline);
    out += buf;
  }
  return out;
}

}  // namespace vilivo::eval
