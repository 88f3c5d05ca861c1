#include "eval/regression.h"

#include <algorithm>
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
      const std::string field = "entries." + entry + "." + k;
      if (v.is_object()) {
        // Over seeds: {"mean": m, "std": s, "n": n}.
        for (const auto& [sk, sv] : v.items())
          if (sk != "mean" && sk != "std" && sk != "n")
            throw InputError(name, field + "." + sk, "mean, std and n (a metric over seeds)", "unknown key");
        const auto number = [&](const char* key) {
          if (!v.contains(key) || !v[key].is_number() || !std::isfinite(v[key].get<double>()))
            throw InputError(name, field + "." + key, "a finite number", v.contains(key) ? v[key].dump() : "absent");
          return v[key].get<double>();
        };
        Spread sp;
        sp.mean = number("mean");
        sp.std = number("std");
        const double n = number("n");
        if (!(n >= 2 && n <= 1e6 && n == std::floor(n)) || sp.std < 0.0)
          throw InputError(name, field, "n an integer of at least 2 seeds and std >= 0",
                           "n " + v["n"].dump() + ", std " + v["std"].dump());
        sp.n = static_cast<size_t>(n);
        e[k] = sp.mean;
        b.spreads[entry][k] = sp;
        continue;
      }
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw InputError(name, field, "a finite number or {mean, std, n}", v.dump());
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
  for (const auto& [k, v] : b.entries) {
    json values = json::object();
    const auto sp = b.spreads.find(k);
    for (const auto& [metric, value] : v) {
      const Spread* s = nullptr;
      if (sp != b.spreads.end())
        if (const auto it = sp->second.find(metric); it != sp->second.end()) s = &it->second;
      values[metric] = s ? json{{"mean", s->mean}, {"std", s->std}, {"n", s->n}} : json(value);
    }
    e[k] = values;
  }
  j["entries"] = e;
  return j;
}

double studentT975(size_t df) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  VILIVO_CHECK(df >= 1);
  if (df <= 30) return t[df - 1];
  if (df <= 60) return 2.042 + (2.000 - 2.042) * (static_cast<double>(df) - 30.0) / 30.0;
  return df <= 120 ? 2.000 + (1.980 - 2.000) * (static_cast<double>(df) - 60.0) / 60.0 : 1.960;
}

double Spread::ci95Half() const { return studentT975(n - 1) * std / std::sqrt(static_cast<double>(n)); }

Spread spreadOf(const std::vector<double>& values) {
  Spread s;
  s.n = values.size();
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  if (values.size() >= 2) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return s;
}

std::vector<MetricCheck> checkAgainstBaseline(const Baseline& b, const std::string& entry,
                                              const MetricValues& values, const MetricSpreads* run_spreads) {
  std::vector<MetricCheck> out;
  const auto it = b.entries.find(entry);
  if (it == b.entries.end()) return out;
  const auto spreads = b.spreads.find(entry);
  for (const auto& [metric, base] : it->second) {
    const auto tol_it = b.per_metric.find(metric);
    const Tolerance& tol = tol_it == b.per_metric.end() ? b.tolerance : tol_it->second;
    MetricCheck c;
    c.entry = entry;
    c.metric = metric;
    c.baseline = base;
    c.limit = base * (1.0 + tol.relative) + tol.absolute;
    const Spread* sb = nullptr;
    if (spreads != b.spreads.end())
      if (const auto s = spreads->second.find(metric); s != spreads->second.end()) sb = &s->second;
    if (sb) {
      Spread sr;
      sr.std = sb->std;
      if (run_spreads)
        if (const auto s = run_spreads->find(metric); s != run_spreads->end() && s->second.n >= 2) sr = s->second;
      c.by_spread = true;
      c.baseline_seeds = sb->n;
      c.run_seeds = sr.n;
      c.interval = studentT975(sr.n >= 2 ? sb->n + sr.n - 2 : sb->n - 1) *
                   std::sqrt(sb->std * sb->std / static_cast<double>(sb->n) +
                             sr.std * sr.std / static_cast<double>(sr.n));
      c.limit = sb->mean + c.interval + tol.absolute;
    }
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
    std::snprintf(buf, sizeof buf, "%-9s %-30s %-34s value %-12.6g limit %-12.6g (baseline %.6g",
                  status, c.entry.empty() ? "-" : c.entry.c_str(), c.metric.c_str(), c.value,
                  c.limit, c.baseline);
    out += buf;
    if (c.by_spread) {
      std::snprintf(buf, sizeof buf, " over %zu seeds, run over %zu; change %+.6g against an interval of %.6g",
                    c.baseline_seeds, c.run_seeds, c.value - c.baseline, c.interval);
      out += buf;
    }
    out += ")\n";
  }
  return out;
}

}  // namespace vilivo::eval
