#include "eval/regression.h"

#include <gtest/gtest.h>

#include "eval/metrics_json.h"
#include "eval/testing.h"
#include "vilivo/core/error.h"

namespace vilivo::eval {
namespace {

using nlohmann::json;

Baseline oneEntry() {
  return parseBaseline(json::parse(R"({
    "schema": "vilivo-baseline/1",
    "tolerance": {"relative": 0.1, "absolute": 0.01},
    "tolerances": {"ate.rot_deg.rmse": 0.5},
    "entries": {"park/scan": {"ate.trans_m.rmse": 1.0, "ate.rot_deg.rmse": 2.0}}
  })"), "b.json");
}

MetricCheck::Status statusOf(const std::vector<MetricCheck>& c, const std::string& metric) {
  for (const auto& x : c)
    if (x.metric == metric) return x.status;
  ADD_FAILURE() << metric;
  return MetricCheck::Status::kMissing;
}

TEST(Regression, LimitIsBaselineTimesOnePlusRelativePlusAbsolute) {
  const Baseline b = oneEntry();
  auto c = checkAgainstBaseline(b, "park/scan", {{"ate.trans_m.rmse", 1.109}, {"ate.rot_deg.rmse", 2.9}});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[1].limit, 1.0 * 1.1 + 0.01);  // map order: ate.rot_deg, then ate.trans_m
  EXPECT_DOUBLE_EQ(c[0].limit, 2.0 * 1.5 + 0.01);  // its own relative 50 %, the default absolute
  EXPECT_EQ(statusOf(c, "ate.trans_m.rmse"), MetricCheck::Status::kPass);
  EXPECT_EQ(statusOf(c, "ate.rot_deg.rmse"), MetricCheck::Status::kPass);  // its own 50 %
  EXPECT_FALSE(anyRegression(c));
  c = checkAgainstBaseline(b, "park/scan", {{"ate.trans_m.rmse", 1.111}, {"ate.rot_deg.rmse", 1.0}});
  EXPECT_EQ(statusOf(c, "ate.trans_m.rmse"), MetricCheck::Status::kRegressed);
  EXPECT_TRUE(anyRegression(c));
  EXPECT_NE(formatChecks(c).find("REGRESSED"), std::string::npos);
}

TEST(Regression, AMissingMetricIsARegression) {
  const auto c = checkAgainstBaseline(oneEntry(), "park/scan", {{"ate.trans_m.rmse", 0.5}});
  EXPECT_EQ(statusOf(c, "ate.rot_deg.rmse"), MetricCheck::Status::kMissing);
  EXPECT_TRUE(anyRegression(c));
  EXPECT_TRUE(checkAgainstBaseline(oneEntry(), "other/mode", {}).empty());
}

TEST(Regression, AMetricsFileServesAsABaseline) {
  const Trajectory gt = testing::wiggle(300);
  Trajectory est = gt;
  for (std::size_t k = 0; k < est.size(); ++k) est[k].T_W_B.translation().x() += 0.001 * k;
  const json m = metricsToJson(evaluate(gt, est, EvalOptions{}));
  const Baseline b = parseBaseline(m, "metrics.json");
  ASSERT_EQ(b.entries.count(""), 1u);
  EXPECT_EQ(b.entries.at("").size(), defaultRegressionMetrics().size());
  const MetricValues same = flattenMetrics(m);
  EXPECT_FALSE(anyRegression(checkAgainstBaseline(b, "", same)));
  MetricValues worse = same;
  worse["summary.ate_trans_m_rmse"] *= 1.5;
  EXPECT_TRUE(anyRegression(checkAgainstBaseline(b, "", worse)));
  EXPECT_THROW(parseBaseline(m, "metrics.json", {"no.such.metric"}), InputError);
}

TEST(Regression, RoundTripsThroughJson) {
  const Baseline b = oneEntry();
  const Baseline c = parseBaseline(baselineToJson(b), "again");
  EXPECT_DOUBLE_EQ(c.tolerance.absolute, 0.01);
  EXPECT_DOUBLE_EQ(c.per_metric.at("ate.rot_deg.rmse").relative, 0.5);
  EXPECT_DOUBLE_EQ(c.entries.at("park/scan").at("ate.trans_m.rmse"), 1.0);
}

TEST(Regression, MalformedBaselinesAreInputErrors) {
  EXPECT_THROW(parseBaseline(json::parse(R"({"entries": {}})"), "b"), InputError);
  EXPECT_THROW(parseBaseline(json::parse(R"({"schema": "x", "entries": {}})"), "b"), InputError);
  EXPECT_THROW(parseBaseline(json::parse(R"({"schema": "vilivo-baseline/1"})"), "b"), InputError);
  EXPECT_THROW(parseBaseline(json::parse(R"({"schema": "vilivo-baseline/1", "entries": {"a": {"m": "x"}}})"), "b"),
               InputError);
  EXPECT_THROW(parseBaseline(json::parse(R"({"schema": "vilivo-baseline/1", "tolerance": -1, "entries": {}})"), "b"),
               InputError);
  EXPECT_THROW(loadBaseline("/nonexistent/baseline.json"), InputError);
}

}  // namespace
}  // namespace vilivo::eval
