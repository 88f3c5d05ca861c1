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

// A baseline over seeds: a change inside the seed-to-seed interval passes whatever the tolerance,
// one beyond it regresses; the interval of a single-seed run assumes the baseline's spread.
TEST(Regression, ABaselineOverSeedsGatesOnTheSpread) {
  const json j = json::parse(R"({"schema": "vilivo-baseline/1", "tolerance": 0.0,
      "entries": {"s/m": {"summary.re_trans_perc_mean": {"mean": 1.0, "std": 0.1, "n": 3},
                          "summary.ate_trans_m_rmse": 0.5}}})");
  const Baseline b = parseBaseline(j, "baseline.json");
  ASSERT_EQ(b.spreads.at("s/m").size(), 1u);
  EXPECT_EQ(b.spreads.at("s/m").at("summary.re_trans_perc_mean").n, 3u);
  // Round trip keeps the spread.
  const Baseline back = parseBaseline(baselineToJson(b), "again.json");
  EXPECT_DOUBLE_EQ(back.spreads.at("s/m").at("summary.re_trans_perc_mean").std, 0.1);
  EXPECT_DOUBLE_EQ(back.entries.at("s/m").at("summary.ate_trans_m_rmse"), 0.5);

  // Three seeds of the run, std 0.1: the interval is t(0.975, 4) sqrt(0.01/3 + 0.01/3) = 0.2267.
  MetricSpreads run;
  run["summary.re_trans_perc_mean"] = Spread{3, 1.2, 0.1};
  auto checks = checkAgainstBaseline(b, "s/m", {{"summary.re_trans_perc_mean", 1.2}, {"summary.ate_trans_m_rmse", 0.5}}, &run);
  ASSERT_EQ(checks.size(), 2u);
  const MetricCheck* re = checks[0].metric == "summary.re_trans_perc_mean" ? &checks[0] : &checks[1];
  EXPECT_TRUE(re->by_spread);
  EXPECT_NEAR(re->interval, 2.776 * std::sqrt(0.02 / 3.0), 1e-9);
  EXPECT_NEAR(re->limit, 1.0 + re->interval, 1e-12);
  EXPECT_EQ(re->status, MetricCheck::Status::kPass) << "+0.2 is inside the interval of 0.227";
  run["summary.re_trans_perc_mean"].mean = 1.25;
  checks = checkAgainstBaseline(b, "s/m", {{"summary.re_trans_perc_mean", 1.25}, {"summary.ate_trans_m_rmse", 0.5}}, &run);
  EXPECT_TRUE(anyRegression(checks)) << "+0.25 is beyond it";
  // One seed: t(0.975, 2) sqrt(0.01/3 + 0.01) = 0.497.
  checks = checkAgainstBaseline(b, "s/m", {{"summary.re_trans_perc_mean", 1.45}, {"summary.ate_trans_m_rmse", 0.5}});
  EXPECT_FALSE(anyRegression(checks));
  checks = checkAgainstBaseline(b, "s/m", {{"summary.re_trans_perc_mean", 1.55}, {"summary.ate_trans_m_rmse", 0.5}});
  EXPECT_TRUE(anyRegression(checks));
  EXPECT_NE(formatChecks(checks).find("over 3 seeds"), std::string::npos) << formatChecks(checks);
  // The single-value metric keeps the tolerance (0 here): any increase regresses.
  checks = checkAgainstBaseline(b, "s/m", {{"summary.re_trans_perc_mean", 1.0}, {"summary.ate_trans_m_rmse", 0.51}});
  EXPECT_TRUE(anyRegression(checks));
}

TEST(Regression, MalformedSpreadsAreInputErrors) {
  for (const char* bad : {R"({"mean": 1.0, "std": 0.1})", R"({"mean": 1.0, "std": 0.1, "n": 1})",
                          R"({"mean": 1.0, "std": -0.1, "n": 3})", R"({"mean": "x", "std": 0.1, "n": 3})",
                          R"({"mean": 1.0, "std": 0.1, "n": 2.5})", R"({"mean": 1.0, "std": 0.1, "n": 3, "ci": 1})"}) {
    const json j = json::parse(std::string(R"({"schema": "vilivo-baseline/1", "entries": {"s/m": {"re": )") + bad + "}}}");
    try {
      parseBaseline(j, "b.json");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("entries.s/m.re"), std::string::npos) << e.what();
    }
  }
}

TEST(Regression, StudentTQuantiles) {
  EXPECT_DOUBLE_EQ(studentT975(1), 12.706);
  EXPECT_DOUBLE_EQ(studentT975(4), 2.776);
  EXPECT_NEAR(studentT975(1000), 1.96, 1e-12);
  const Spread s = spreadOf({1.0, 2.0, 3.0});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std, 1.0);
}

}  // namespace
}  // namespace vilivo::eval
