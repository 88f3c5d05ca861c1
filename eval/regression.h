// The regression check: metrics of a run against a baseline, so CI can gate on accuracy.
// Every metric is an error (lower is better); a metric regressed when
//   value > baseline * (1 + relative) + absolute,
// and a metric the baseline names but the run lacks counts as a regression too (a length that
// stopped producing segments is a failure, not a pass). The baseline file format
// ("vilivo-baseline/1") is described in docs/dashboard.md; a metrics file of `vilivo eval`
// also serves as a baseline with one unnamed entry.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vilivo::eval {

inline constexpr const char* kBaselineSchema = "vilivo-baseline/1";

struct Tolerance {
  double relative = 0.10;
  double absolute = 0.0;
};

// Metric names compared when a metrics file serves as the baseline.
const std::vector<std::string>& defaultRegressionMetrics();

using MetricValues = std::map<std::string, double>;

struct Baseline {
  Tolerance tolerance;                           // the default for every metric
  std::map<std::string, Tolerance> per_metric;   // overrides by metric name
  std::map<std::string, MetricValues> entries;   // by "scenario/mode" ("" for a single run)
};

// Parses a baseline file or, when `j` is a metrics file, makes a one-entry baseline (entry "")
// of `metrics` (default: defaultRegressionMetrics()). Throws InputError naming `name`.
Baseline parseBaseline(const nlohmann::json& j, const std::string& name,
                       const std::vector<std::string>& metrics = {});
Baseline loadBaseline(const std::string& path, const std::vector<std::string>& metrics = {});
nlohmann::json baselineToJson(const Baseline& baseline);

struct MetricCheck {
  enum class Status { kPass, kRegressed, kMissing };
  std::string entry, metric;
  double baseline = 0.0, value = 0.0, limit = 0.0;
  Status status = Status::kPass;
};

// Checks `values` against the baseline entry `entry`; empty when the baseline has no such entry.
std::vector<MetricCheck> checkAgainstBaseline(const Baseline& baseline, const std::string& entry,
                                              const MetricValues& values);
bool anyRegression(const std::vector<MetricCheck>& checks);
// A plain-text table of the checks, one a line.
std::string formatChecks(const std::vector<MetricCheck>& checks);

}  // namespace vilivo::eval
