// Tests of `vilivo eval` and `vilivo dashboard` as programs (exit codes, files), and of the
// dashboard page in a real browser (headless Chromium; skipped when it is not installed).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <regex>

#include "eval/testing.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/tum.h"

#ifndef VILIVO_CLI
#error "VILIVO_CLI must name the vilivo program"
#endif

namespace vilivo::eval {
namespace {

namespace fs = std::filesystem;

// Runs a shell command; returns its exit code and its stdout + stderr in `out`.
int run(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string text;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) text.append(buf.data(), n);
  const int status = ::pclose(p);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
const std::string kVilivo = std::string("'") + VILIVO_CLI + "'";

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::freshDir("cli");
    const Trajectory gt = testing::wiggle(400);
    writeTum((dir_ / "gt.tum").string(), gt);
    for (double drift : {0.001, 0.003}) {
      Trajectory est = gt;
      for (std::size_t k = 0; k < est.size(); ++k) est[k].T_W_B.translation().y() += drift * double(k);
      writeTum((dir_ / (drift < 0.002 ? "good.tum" : "worse.tum")).string(), est);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string eval(const std::string& est, const std::string& extra = "") const {
    return kVilivo + " eval --gt " + q(dir_ / "gt.tum") + " --est " + q(dir_ / est) + " " + extra;
  }
  fs::path dir_;
};

TEST_F(EvalCli, WritesTheMetricsFile) {
  std::string out;
  ASSERT_EQ(run(eval("good.tum", "-o " + q(dir_ / "m.json")), &out), 0) << out;
  EXPECT_NE(out.find("RE 10%"), std::string::npos);
  const auto j = nlohmann::json::parse(readFile((dir_ / "m.json").string()));
  EXPECT_EQ(j["schema"], "vilivo-eval-metrics/1");
  EXPECT_EQ(j["relative_error"].size(), 5u);
  EXPECT_TRUE(j["warnings"].empty());
}

// A camera-only estimator's trajectory (the camera's poses, scaled as a monocular one is):
// --est-frame camera moves the ground truth to the camera, sim3 takes the scale out, and the
// scale drift of a scale that changes along the run is said.
TEST_F(EvalCli, CameraTrajectoriesAreComparedWithTheCamerasGroundTruth) {
  const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  const Eigen::Isometry3d T_B_C = rig.find("front")->T_B_C;
  const Trajectory gt = readTum((dir_ / "gt.tum").string());
  Trajectory cam = gt;
  for (std::size_t k = 0; k < cam.size(); ++k) {
    cam[k].T_W_B = cam[k].T_W_B * T_B_C;
    cam[k].T_W_B.translation() *= 0.2 * (1.0 + 0.5 * double(k) / double(cam.size()));  // scale 0.2, drifting
  }
  writeTum((dir_ / "cam.tum").string(), cam);
  std::string out;
  ASSERT_EQ(run(eval("cam.tum", "--align sim3 --est-frame camera --rig scenes/rigs/default-640x400.yaml --camera front"),
                &out), 0) << out;
  EXPECT_NE(out.find("ground truth moved to camera front"), std::string::npos) << out;
  EXPECT_NE(out.find("scale drift"), std::string::npos) << out;
  // Without the rig it is refused, naming what is missing.
  EXPECT_EQ(run(eval("cam.tum", "--est-frame camera"), &out), 2) << out;
  EXPECT_NE(out.find("--rig"), std::string::npos) << out;
}

TEST_F(EvalCli, TooLongLengthIsAWarningInTheJson) {
  std::string out;
  ASSERT_EQ(run(eval("good.tum", "--lengths 2,5000 -o " + q(dir_ / "m.json")), &out), 0) << out;
  const auto j = nlohmann::json::parse(readFile((dir_ / "m.json").string()));
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("5000m"), std::string::npos);
  EXPECT_EQ(j["relative_error"][1]["num_segments"], 0);
}

TEST_F(EvalCli, BadInputExitsTwoWithTheFileAndLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"html.tum", "<html><body>not a trajectory</body></html>\n"},
      {"nan.tum", "100.0 0 0 0 0 0 0 1\n100.1 nan 0 0 0 0 0 1\n"},
      {"quat.tum", "100.0 0 0 0 0 0 0 1\n100.1 0 0 0 0 0 0 2\n"},
      {"empty.tum", "# nothing\n"},
      {"late.tum", "900.0 0 0 0 0 0 0 1\n900.1 1 0 0 0 0 0 1\n"},   // no association
      {"one.tum", "100.0 0 0 0 0 0 0 1\n900.1 1 0 0 0 0 0 1\n"},    // one match
  };
  for (const auto& [name, text] : cases) {
    writeFileAtomic((dir_ / name).string(), text);
    std::string out;
    EXPECT_EQ(run(eval(name), &out), 2) << name << ": " << out;
    EXPECT_NE(out.find(name), std::string::npos) << out;
    EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
  }
  std::string out;
  EXPECT_NE(run(eval("good.tum", "--align rigid"), &out), 0);
  EXPECT_EQ(run(eval("good.tum", "--baseline " + q(dir_ / "absent.json")), &out), 2) << out;
}

// -o naming an input is refused before anything is written, and the input is left as it was.
TEST_F(EvalCli, TheMetricsNeverReplaceAnInput) {
  const std::string before = readFile((dir_ / "gt.tum").string());
  for (const std::string& target : {std::string("gt.tum"), std::string("good.tum"), std::string("./gt.tum")}) {
    std::string out;
    EXPECT_EQ(run("cd " + q(dir_) + " && " + kVilivo + " eval --gt gt.tum --est good.tum -o " + target, &out), 2)
        << target << ": " << out;
    EXPECT_NE(out.find("a file other than the inputs"), std::string::npos) << out;
  }
  EXPECT_EQ(readFile((dir_ / "gt.tum").string()), before);
}

// A finite trajectory whose metrics overflow (a position of 1e300) is an error, not a null in the JSON.
TEST_F(EvalCli, MetricsThatOverflowAreAnError) {
  std::string text = readFile((dir_ / "good.tum").string());
  const size_t line = text.find('\n', text.size() / 2) + 1;
  const size_t sp = text.find(' ', line);
  const size_t sp2 = text.find(' ', sp + 1);
  text.replace(sp + 1, sp2 - sp - 1, "1e300");
  writeFileAtomic((dir_ / "huge.tum").string(), text);
  std::string out;
  EXPECT_EQ(run(eval("huge.tum", "-o " + q(dir_ / "m.json")), &out), 2) << out;
  EXPECT_NE(out.find("huge.tum"), std::string::npos) << out;
  EXPECT_NE(out.find("non-finite"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

TEST_F(EvalCli, BaselineGatesOnRegression) {
  ASSERT_EQ(run(eval("good.tum", "-o " + q(dir_ / "base.json"))), 0);
  std::string out;
  EXPECT_EQ(run(eval("good.tum", "--baseline " + q(dir_ / "base.json") + " --tolerance 0"), &out), 0) << out;
  EXPECT_EQ(run(eval("worse.tum", "--baseline " + q(dir_ / "base.json")), &out), 1) << out;
  EXPECT_NE(out.find("REGRESSED"), std::string::npos);
  // A loose enough tolerance lets the worse run pass.
  EXPECT_EQ(run(eval("worse.tum", "--baseline " + q(dir_ / "base.json") + " --tolerance 10"), &out), 0) << out;
}

bool haveMatplotlib() { return run("/usr/bin/python3 -c 'import matplotlib, numpy'") == 0; }

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(c)) return c;
  return "";
}

class DashboardCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::freshDir("dash");
    results_ = root_ / "results";
    testing::makeRun(results_, "outdoor-park", "scan+feature", "r1", "aaaa111", "2025-01-01T00:00:00Z", 0.001);
    testing::makeRun(results_, "outdoor-park", "scan+feature", "r2", "bbbb222", "2025-01-02T00:00:00Z", 0.0015, true, true);
    testing::makeRun(results_, "outdoor-park", "odometry", "r2", "bbbb222", "2025-01-02T00:00:00Z", 0.01);
    testing::makeRun(results_, "indoor-navi", "scan-only", "r2", "bbbb222", "2025-01-02T00:00:00Z", 0.002);
    html_ = root_ / "report" / "index.html";
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_, results_, html_;
};

TEST_F(DashboardCli, WritesThePageAndGatesOnTheBaseline) {
  std::string out;
  ASSERT_EQ(run(kVilivo + " dashboard " + q(results_) + " -o " + q(html_) + " --write-baseline " +
                    q(root_ / "baseline.json"), &out), 0) << out;
  const std::string page = readFile(html_.string());
  if (haveMatplotlib()) {
    // 2 scenarios x 4 figures, and one inspection image.
    std::size_t n = 0;
    for (std::size_t p = page.find("<img "); p != std::string::npos; p = page.find("<img ", p + 1)) ++n;
    EXPECT_EQ(n, 9u) << out;
    EXPECT_EQ(out.find("warning: plots"), std::string::npos) << out;
  }
  EXPECT_EQ(run(kVilivo + " dashboard " + q(results_) + " --no-plots -o " + q(html_) + " --baseline " +
                    q(root_ / "baseline.json"), &out), 0) << out;
  // A new, worse run of one mode regresses.
  testing::makeRun(results_, "outdoor-park", "scan+feature", "r3", "cccc333", "2025-01-03T00:00:00Z", 0.004);
  EXPECT_EQ(run(kVilivo + " dashboard " + q(results_) + " --no-plots -o " + q(html_) + " --baseline " +
                    q(root_ / "baseline.json"), &out), 1) << out;
  EXPECT_NE(out.find("REGRESSED outdoor-park/scan+feature"), std::string::npos) << out;
  EXPECT_EQ(run(kVilivo + " dashboard " + q(root_ / "nope") + " -o " + q(html_), &out), 2) << out;
}

// The page in a real browser: it loads from file:// with networking off, every image decodes
// (the page's own script counts naturalWidth > 0 into data-images-*), the table has one row per
// scenario/mode, and a screenshot renders. The screenshot is kept beside the test binary.
TEST_F(DashboardCli, HeadlessChromiumLoadsEveryImageAndTheTable) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  if (!haveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib: no plots to load";
  std::string out;
  ASSERT_EQ(run(kVilivo + " dashboard " + q(results_) + " -o " + q(html_), &out), 0) << out;
  const fs::path profile = root_ / "chromium-profile";
  fs::create_directories(profile);
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=" + q(profile);
  const std::string url = "file://" + html_.string();
  std::string dom;
  ASSERT_EQ(run("timeout 120 " + browser + flags + " --virtual-time-budget=5000 --dump-dom '" + url +
                    "' 2>/dev/null", &dom), 0) << dom;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-images-total=\"(\\d+)\" data-images-loaded=\"(\\d+)\"")))
      << dom.substr(0, 2000);
  EXPECT_EQ(m[1].str(), "9");
  EXPECT_EQ(m[1].str(), m[2].str()) << "some images did not decode";
  std::size_t rows = 0;
  for (std::size_t p = dom.find("<tr class=\"result-row"); p != std::string::npos;
       p = dom.find("<tr class=\"result-row", p + 1))
    ++rows;
  EXPECT_EQ(rows, 3u);
  EXPECT_NE(dom.find("data-scenario=\"indoor-navi\" data-mode=\"scan-only\""), std::string::npos);

  const fs::path shot = fs::path(VILIVO_EVAL_TEST_BINARY_DIR) / "dashboard_screenshot.png";
  fs::remove(shot);
  ASSERT_EQ(run("timeout 120 " + browser + flags + " --window-size=1280,2000 --screenshot=" + q(shot) +
                    " '" + url + "'", &out), 0) << out;
  ASSERT_TRUE(fs::exists(shot)) << out;
  const std::string png = readFile(shot.string());
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(png.size(), 20000u);  // a rendered page with plots, not a blank canvas
}

}  // namespace
}  // namespace vilivo::eval
