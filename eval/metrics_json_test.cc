#include "eval/metrics_json.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eval/testing.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval {
namespace {

EvalResult driftingResult() {
  const Trajectory gt = testing::wiggle(400);
  Trajectory est = gt;
  for (std::size_t k = 0; k < est.size(); ++k) est[k].T_W_B.translation().y() += 0.002 * k;
  EvalOptions o;
  o.lengths = {5.0, 1000.0};
  return evaluate(gt, est, o);
}

TEST(MetricsJson, HoldsTheSchemaTheStatisticsAndTheWarnings) {
  const EvalResult r = driftingResult();
  const nlohmann::json j = metricsToJson(r);
  EXPECT_EQ(j["schema"], kMetricsSchema);
  EXPECT_EQ(j["inputs"]["num_matches"], 400);
  EXPECT_EQ(j["alignment"]["type"], "se3");
  EXPECT_DOUBLE_EQ(j["ate"]["trans_m"]["rmse"].get<double>(), r.ate_trans.rmse);
  ASSERT_EQ(j["relative_error"].size(), 2u);
  EXPECT_EQ(j["relative_error"][0]["label"], "5m");
  EXPECT_TRUE(j["relative_error"][0]["percent"].is_null());
  EXPECT_DOUBLE_EQ(j["relative_error"][0]["trans_perc"]["median"].get<double>(),
                   r.relative_errors[0].trans_perc.median);
  EXPECT_EQ(j["relative_error"][1]["trans_perc"]["num_samples"], 0);
  EXPECT_FALSE(j["relative_error"][1]["trans_perc"].contains("mean"));
  EXPECT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["summary"]["re_num_lengths"], 1);
  EXPECT_DOUBLE_EQ(j["summary"]["re_trans_perc_mean"].get<double>(), r.relative_errors[0].trans_perc.mean);
  EXPECT_EQ(j["samples"]["ate"]["trans_m"].size(), 400u);
  EXPECT_EQ(j["samples"]["relative_error"][0]["trans_perc"].size(), r.relative_errors[0].samples.size());
  EXPECT_FALSE(metricsToJson(r, MetricsJsonOptions{false}).contains("samples"));
}

TEST(MetricsJson, FlattensToNamedScalars) {
  const auto m = flattenMetrics(metricsToJson(driftingResult()));
  EXPECT_TRUE(m.count("ate.trans_m.rmse"));
  EXPECT_TRUE(m.count("ate.rot_deg.max"));
  EXPECT_TRUE(m.count("re.5m.trans_perc.median"));
  EXPECT_TRUE(m.count("re.5m.rot_deg_per_m.mean"));
  EXPECT_FALSE(m.count("re.1000m.trans_perc.median"));  // no samples, no metric
  EXPECT_TRUE(m.count("summary.re_trans_perc_mean"));
  EXPECT_GT(m.at("ate.trans_m.rmse"), 0.0);
}

TEST(MetricsJson, ReadsBackAndRejectsOtherFiles) {
  const auto dir = testing::freshDir("metrics");
  const std::string good = (dir / "m.json").string();
  writeFileAtomic(good, metricsToJson(driftingResult()).dump());
  EXPECT_EQ(readMetricsJson(good)["schema"], kMetricsSchema);
  const std::string other = (dir / "other.json").string();
  writeFileAtomic(other, "{\"schema\": \"something-else\"}");
  EXPECT_THROW(readMetricsJson(other), InputError);
  const std::string garbage = (dir / "garbage.json").string();
  writeFileAtomic(garbage, "0 1 2 3 0 0 0 1\n");
  EXPECT_THROW(readMetricsJson(garbage), InputError);
  EXPECT_THROW(readMetricsJson((dir / "absent.json").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vilivo::eval
