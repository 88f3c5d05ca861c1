// The regression check: metrics of a run against a baseline, so CI can gate on accuracy.
// Every metric is an error (lower is better); a metric regressed when
//   value > baseline * (1 + relative) + absolute,
// and a metric the baseline names but the run lacks counts as a regression too (a length that
// stopped producing segments is a failure, not a pass). Where the baseline gives a metric over
// several seeds (its mean, standard deviation and count), the check is on the spread instead: the
// run (the mean of its own seeds, or one value) regressed when it exceeds the baseline's mean by
// more than the 95 % interval of the difference of two means,
//   t(0.975, n_b + n_r - 2) * sqrt(s_b^2 / n_b + s_r^2 / n_r) + absolute
// (s_r = s_b for a run of one seed), so a change smaller than the seed-to-seed spread is not called
// a regression and a larger one is, however small the tolerance. The baseline file format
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

// A metric over n seeds: their mean and sample standard deviation.
struct Spread {
  size_t n = 1;
  double mean = 0.0;
  double std = 0.0;
  // The half-width of the mean's 95 % interval, t(0.975, n - 1) std / sqrt(n) (n >= 2).
  double ci95Half() const;
};
using MetricSpreads = std::map<std::string, Spread>;

struct Baseline {
  Tolerance tolerance;                           // the default for every metric
  std::map<std::string, Tolerance> per_metric;   // overrides by metric name
  std::map<std::string, MetricValues> entries;   // by "scenario/mode" ("" for a single run); means
  std::map<std::string, MetricSpreads> spreads;  // the metrics of an entry given over >= 2 seeds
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
  // Checked on the seeds' spread: the seeds of the baseline and of the run, and the interval's
  // half-width (limit = baseline + interval + absolute).
  bool by_spread = false;
  size_t baseline_seeds = 1, run_seeds = 1;
  double interval = 0.0;
};

// Checks `values` against the baseline entry `entry`; empty when the baseline has no such entry.
// `run_spreads`, when given, holds the run's metrics over its seeds (values then hold their means).
std::vector<MetricCheck> checkAgainstBaseline(const Baseline& baseline, const std::string& entry,
                                              const MetricValues& values,
                                              const MetricSpreads* run_spreads = nullptr);

// t(0.975, df), Student's t quantile for a two-sided 95 % interval (df >= 1).
double studentT975(size_t df);
// The n, mean and sample standard deviation of values (std 0 for one value).
Spread spreadOf(const std::vector<double>& values);
bool anyRegression(const std::vector<MetricCheck>& checks);
// A plain-text table of the checks, one a line.
std::string formatChecks(const std::vector<MetricCheck>& checks);

}  // namespace vilivo::eval
