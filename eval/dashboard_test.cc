#include "eval/dashboard.h"

#include <gtest/gtest.h>

#include <regex>

#include "eval/testing.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval {
namespace {

namespace fs = std::filesystem;

int count(const std::string& hay, const std::string& needle) {
  int n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

class Dashboard : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::freshDir("dashboard");
    testing::makeRun(root_, "outdoor-park", "scan+feature", "20250101T000000Z-aaaa", "aaaa111", "2025-01-01T00:00:00Z", 0.001);
    testing::makeRun(root_, "outdoor-park", "scan+feature", "20250102T000000Z-bbbb", "bbbb222", "2025-01-02T00:00:00Z", 0.002, true, true);
    testing::makeRun(root_, "outdoor-park", "odometry", "20250102T000000Z-bbbb", "bbbb222", "2025-01-02T00:00:00Z", 0.01);
    testing::makeRun(root_, "indoor-navi", "scan-only", "20250102T000000Z-bbbb", "bbbb222", "2025-01-02T00:00:00Z", 0.003, false);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(Dashboard, ScansTheTreeInOrderAndPicksTheLatestRun) {
  const ResultsTree t = scanResults(root_.string());
  ASSERT_EQ(t.runs.size(), 4u);
  EXPECT_EQ(t.runs[0].scenario, "indoor-navi");
  EXPECT_TRUE(t.runs[0].metrics_computed);  // no metrics.json: evaluated from the TUM files
  const auto latest = t.latest();
  ASSERT_EQ(latest.size(), 3u);
  EXPECT_EQ(latest[2]->entry(), "outdoor-park/scan+feature");
  EXPECT_EQ(latest[2]->commit, "bbbb222");
  EXPECT_EQ(latest[2]->inspection_images.size(), 1u);
}

TEST_F(Dashboard, TableHasOneRowPerScenarioAndModeWithPassAndFail) {
  const ResultsTree t = scanResults(root_.string());
  Baseline b = baselineFromResults(t, Tolerance{0.1, 0.0});
  ASSERT_EQ(b.entries.size(), 3u);
  // Tighten one entry so the latest run fails it, and add an entry with no run.
  b.entries["outdoor-park/odometry"]["summary.ate_trans_m_rmse"] *= 0.5;
  const fs::path html = root_ / "out" / "index.html";
  DashboardOptions o;
  o.output = html.string();
  o.baseline = &b;
  o.plots = false;
  DashboardSummary s = writeDashboard(t, o);
  EXPECT_EQ(s.rows, 3);
  EXPECT_EQ(s.images, 1);  // the inspection image
  EXPECT_TRUE(s.regression);
  const std::string page = readFile(html.string());
  EXPECT_EQ(count(page, "<tr class=\"result-row"), 3);
  EXPECT_EQ(count(page, "data-status=\"fail\""), 1);
  EXPECT_EQ(count(page, "data-status=\"pass\""), 2);
  EXPECT_NE(page.find("data-scenario=\"outdoor-park\" data-mode=\"odometry\" data-status=\"fail\""), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);  // nothing from the network
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_NE(page.find("data-regression=\"true\""), std::string::npos);

  // The untouched baseline passes; one naming a missing scenario fails.
  const Baseline good = baselineFromResults(t, Tolerance{0.1, 0.0});
  o.baseline = &good;
  EXPECT_FALSE(writeDashboard(t, o).regression);
  Baseline extra = good;
  extra.entries["gone/mode"]["summary.ate_trans_m_rmse"] = 1.0;
  o.baseline = &extra;
  s = writeDashboard(t, o);
  EXPECT_TRUE(s.regression);
  EXPECT_NE(readFile(html.string()).find("missing-entry"), std::string::npos);
}

TEST_F(Dashboard, WithoutABaselineEveryRowSaysSo) {
  DashboardOptions o;
  o.output = (root_ / "plain.html").string();
  o.plots = false;
  const DashboardSummary s = writeDashboard(scanResults(root_.string()), o);
  EXPECT_FALSE(s.regression);
  EXPECT_EQ(count(readFile(o.output), "data-status=\"nobaseline\""), 3);
}

TEST_F(Dashboard, MalformedInputIsAnInputError) {
  EXPECT_THROW(scanResults((root_ / "nope").string()), InputError);
  writeFileAtomic((root_ / "outdoor-park" / "odometry" / "20250102T000000Z-bbbb" / "run.json").string(), "{commit");
  EXPECT_THROW(scanResults(root_.string()), InputError);
}

TEST_F(Dashboard, ARunWithNothingToScoreIsAWarning) {
  const fs::path d = root_ / "indoor-park" / "scan-only" / "r1";
  fs::create_directories(d);
  writeFileAtomic((d / "run.json").string(), R"({"commit": "c", "time": "2025-01-03T00:00:00Z"})");
  const ResultsTree t = scanResults(root_.string());
  bool warned = false;
  for (const auto& w : t.warnings) warned |= w.find("no metrics.json") != std::string::npos;
  EXPECT_TRUE(warned);
}

// Runs named <config>.s<seed> are one configuration's seeds: the table shows their mean with its
// interval, --write-baseline keeps the spread, and the gate flags a shift beyond it, not one within.
TEST(DashboardSeeds, SeedGroupsAreMeansWithIntervalsAndGateOnTheSpread) {
  EXPECT_EQ(seedGroupOf("noisy.fitted.information.s12"), "noisy.fitted.information");
  EXPECT_EQ(seedGroupOf("run.s"), "run.s");
  EXPECT_EQ(seedGroupOf("run.sx1"), "run.sx1");
  EXPECT_EQ(seedGroupOf("20250101T000000Z-aaaa"), "20250101T000000Z-aaaa");
  const fs::path root = testing::freshDir("dashboard-seeds");
  const double drifts[] = {0.0010, 0.0012, 0.0014};
  for (int k = 0; k < 3; ++k)
    testing::makeRun(root, "lot", "feature-only", "base.s" + std::to_string(k + 1), "aaaa111",
                     "2025-01-01T00:00:0" + std::to_string(k) + "Z", drifts[k]);
  ResultsTree t = scanResults(root.string());
  auto groups = t.latestGroups();
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].name, "base");
  EXPECT_EQ(groups[0].seeds(), 3u);
  const Spread re = groups[0].spreads.at("summary.re_trans_perc_mean");
  EXPECT_EQ(re.n, 3u);
  EXPECT_GT(re.std, 0.0);
  const Baseline b = baselineFromResults(t, Tolerance{0.0, 0.0});
  ASSERT_EQ(b.spreads.at("lot/feature-only").count("summary.re_trans_perc_mean"), 1u);
  // A new configuration of three seeds within the spread: pass; shifted well beyond it: fail.
  const auto gate = [&](const std::string& name, double shift) {
    for (int k = 0; k < 3; ++k)
      testing::makeRun(root, "lot", "feature-only", name + ".s" + std::to_string(k + 1), "bbbb222",
                       "2025-01-0" + std::to_string(name == "near" ? 2 : 3) + "T00:00:0" + std::to_string(k) + "Z",
                       drifts[k] + shift);
    DashboardOptions o;
    o.output = (root / (name + ".html")).string();
    o.baseline = &b;
    o.plots = false;
    const DashboardSummary s = writeDashboard(scanResults(root.string()), o);
    return std::make_pair(s.regression, readFile(o.output));
  };
  const auto [near_regressed, near_html] = gate("near", 0.00005);
  EXPECT_FALSE(near_regressed);
  EXPECT_NE(near_html.find("3 seeds: mean"), std::string::npos);
  EXPECT_NE(near_html.find("data-seeds=\"3\""), std::string::npos);
  const auto [far_regressed, far_html] = gate("far", 0.002);
  EXPECT_TRUE(far_regressed);
  EXPECT_NE(far_html.find("against &plusmn;"), std::string::npos) << "the page says by how much";
  fs::remove_all(root);
}

// Sweeps: the runs of one swept scenario and field are one robustness section, a row a mode and a
// column a value, with the RE and the share of frames on the odometry; a malformed sweep is an
// InputError naming the field.
TEST(DashboardSweeps, ASweepIsOneTableAndCurveAcrossItsPoints) {
  const fs::path root = testing::freshDir("dashboard-sweeps");
  const double values[] = {0.0, 0.1, 0.2};
  for (int k = 0; k < 3; ++k) {
    const std::string scenario = "lot+perturbations.dropouts.rate_" + std::to_string(k);
    for (const char* mode : {"scan+feature", "odometry"}) {
      const fs::path dir = testing::makeRun(root, scenario, mode, "r1", "aaaa111", "2025-01-01T00:00:00Z",
                                            std::string(mode) == "odometry" ? 0.004 : 0.001 * (k + 1));
      nlohmann::json j = nlohmann::json::parse(readFile((dir / "run.json").string()));
      j["sweep"] = {{"scenario", "lot"}, {"field", "perturbations.dropouts.rate"}, {"value", values[k]}};
      j["frames"] = 100;
      j["odometry_fallbacks"] = 10 * k;
      writeFileAtomic((dir / "run.json").string(), j.dump());
    }
  }
  const ResultsTree t = scanResults(root.string());
  const std::vector<Sweep> sweeps = sweepsOf(t);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].scenario, "lot");
  EXPECT_EQ(sweeps[0].values, (std::vector<double>{0.0, 0.1, 0.2}));
  ASSERT_EQ(sweeps[0].cells.at("scan+feature").size(), 3u);
  EXPECT_EQ(sweeps[0].cells.at("scan+feature")[2].seeds, 1u);
  EXPECT_DOUBLE_EQ(sweeps[0].cells.at("scan+feature")[2].fallback, 0.2);
  // The RE grows with the drift the runs were made with.
  const auto re = [&](int k) { return sweeps[0].cells.at("scan+feature")[k].re; };
  EXPECT_LT(re(0), re(1));
  EXPECT_LT(re(1), re(2));
  DashboardOptions o;
  o.output = (root / "d.html").string();
  o.plots = false;
  writeDashboard(t, o);
  const std::string html = readFile(o.output);
  EXPECT_NE(html.find("<h2>Robustness</h2>"), std::string::npos);
  EXPECT_NE(html.find("id=\"robust_"), std::string::npos);
  EXPECT_NE(html.find("20 % fallback"), std::string::npos);  // 20 of 100 frames at the third value
  // A sweep without its value is an error naming the field.
  const fs::path bad = root / "lot+x_1" / "odometry" / "r1";
  testing::makeRun(root, "lot+x_1", "odometry", "r1", "aaaa111", "2025-01-01T00:00:00Z", 0.001);
  writeFileAtomic((bad / "run.json").string(),
                  "{\"commit\": \"a\", \"time\": \"2025-01-01T00:00:00Z\", \"sweep\": {\"scenario\": \"lot\", \"field\": \"x\"}}");
  try {
    scanResults(root.string());
    FAIL() << "a sweep without its value";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "sweep");
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace vilivo::eval
