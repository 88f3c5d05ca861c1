// The metrics file of `vilivo eval` (schema "vilivo-eval-metrics/1", docs/eval-metrics.md), and
// its flattening into named scalars ("ate.trans_m.rmse", "re.10%.trans_perc.median", ...) that
// the regression check and the dashboard compare.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/evaluation.h"

namespace vilivo::eval {

inline constexpr const char* kMetricsSchema = "vilivo-eval-metrics/1";

struct MetricsJsonOptions {
  bool samples = true;  // include the per-pose and per-segment samples (for plots)
};

nlohmann::json metricsToJson(const EvalResult& result, const MetricsJsonOptions& options = {});

// Reads and checks a metrics file. Throws InputError naming `path` when it is not JSON or not of
// the metrics schema.
nlohmann::json readMetricsJson(const std::string& path);

// Named scalars of a metrics JSON: ate.<trans_m|rot_deg>.<stat>,
// re.<label>.<trans_m|trans_perc|rot_deg|rot_deg_per_m|yaw_deg|gravity_deg>.<stat> for each
// length with samples, and summary.<key>. <stat> is rmse, mean, median, std, min, max.
std::map<std::string, double> flattenMetrics(const nlohmann::json& metrics);

}  // namespace vilivo::eval
