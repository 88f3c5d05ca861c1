// The bad-input corpus (issue 23): tests/data/bad/cases.tsv, made by scripts/make_bad_corpus.py
// from valid files with one thing broken (scenarios, rigs, TUM trajectories, CSM scans, command
// lines), and damaged copies of a small rendered dataset made here. Every case must end the way
// its line says: the exit code, a fragment of the message that names the field or the file, never
// a crash or an "internal error".
#include <gtest/gtest.h>

#include "tests/cli_run.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <cctype>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using Outcome = cli_testing::CliRun;

Outcome vilivo(const std::string& args) { return cli_testing::runCli(args); }

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

struct Case {
  std::string name;
  int exit_code;
  std::string fragment, args;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> corpus() {
  std::vector<Case> cases;
  std::ifstream in("tests/data/bad/cases.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, '\t')) f.push_back(col);
    if (f.size() != 4) continue;  // CorpusIsComplete counts these
    cases.push_back({f[0], std::stoi(f[1]), f[2], f[3]});
  }
  return cases;
}

std::string scratch() { return ::testing::TempDir() + "/vilivo_bad_" + std::to_string(::getpid()); }

void expectOutcome(const std::string& name, const Outcome& r, int exit_code, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, exit_code) << name << ": " << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << name << ": expected '" << fragment << "' in: " << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << name << ": " << r.output;
}

TEST(BadInput, CorpusIsComplete) {
  std::ifstream in("tests/data/bad/cases.tsv");
  ASSERT_TRUE(in.good()) << "tests/data/bad/cases.tsv is missing (scripts/make_bad_corpus.py)";
  size_t lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++lines;
  const std::vector<Case> cases = corpus();
  EXPECT_EQ(cases.size(), lines) << "malformed lines in cases.tsv";
  EXPECT_GE(cases.size(), 300u);
  std::map<std::string, int> names;
  for (const Case& c : cases) EXPECT_EQ(++names[c.name], 1) << c.name << " twice";
}

class BadInputCase : public ::testing::TestWithParam<Case> {};

TEST_P(BadInputCase, EndsAsItsLineSays) {
  const Case& c = GetParam();
  const std::string out = scratch() + "/" + c.name;
  fs::create_directories(out);
  const std::string args = replaceAll(replaceAll(c.args, "{bad}", "tests/data/bad"), "{out}", out);
  expectOutcome(c.name, vilivo(args), c.exit_code, replaceAll(c.fragment, "{bad}", "tests/data/bad"));
  // Nothing was written beside the corpus.
  EXPECT_FALSE(fs::exists("tests/data/bad/" + c.name + ".tmp"));
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputCase, ::testing::ValuesIn(corpus()), [](const auto& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

// A rig file of megabytes is refused by its size before YAML reads it (a 50 MB rig took minutes).
TEST(BadInput, AHugeRigFileIsRefusedBySize) {
  const std::string dir = scratch() + "/huge";
  fs::create_directories(dir);
  {
    std::ifstream in("scenes/rigs/default-640x400.yaml");
    std::ofstream out(dir + "/rig.yaml");
    out << in.rdbuf();
    for (int i = 0; i < 200000; ++i) out << "# padding\n";
  }
  expectOutcome("huge rig", vilivo("calib check " + dir + "/rig.yaml"), 2, "KiB");
  fs::remove_all(dir);
}

// Damaged copies of a small rendered dataset: `dataset verify` names the first bad file or field,
// `run` refuses what it cannot trust: "run" cases read with --no-verify (the parsers and the path
// policy, as for a user's own recording), "run-verified" ones check the files against the manifest.
TEST(BadInput, DamagedDatasets) {
  const std::string root = scratch() + "/datasets";
  const std::string ds = root + "/good";
  fs::create_directories(root);
  ASSERT_EQ(vilivo("sim tests/data/e2e/lot-10s.yaml --resolution 64x40 -o " + ds).exit_code, 0);
  ASSERT_EQ(vilivo("dataset verify " + ds).exit_code, 0);
  const auto read = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const auto write = [](const std::string& p, const std::string& text) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  };
  const std::string manifest = read(ds + "/manifest.json");
  const std::string frame = "cameras/front/rgb/000003.png";
  struct Damage {
    std::string name, command;  // "verify", "run" (--no-verify) or "run-verified"
    int exit_code;
    std::string fragment;
    std::function<void(const std::string&)> apply;
  };
  const std::vector<Damage> damages = {
      {"no-manifest", "verify", 2, "manifest.json", [&](const std::string& d) { fs::remove(d + "/manifest.json"); }},
      {"manifest-not-json", "verify", 2, "manifest.json", [&](const std::string& d) { write(d + "/manifest.json", "{frames: "); }},
      {"manifest-format", "verify", 2, "format",
       [&](const std::string& d) { write(d + "/manifest.json", replaceAll(manifest, "\"vilivo-dataset\"", "\"other\"")); }},
      {"manifest-format-number", "run", 2, "format",
       [&](const std::string& d) { write(d + "/manifest.json", replaceAll(manifest, "\"vilivo-dataset\"", "7")); }},
      {"manifest-version", "verify", 2, "version",
       [&](const std::string& d) { write(d + "/manifest.json", replaceAll(manifest, "\"version\": 1", "\"version\": 99")); }},
      {"truncated-frame", "verify", 2, frame,
       [&](const std::string& d) { const std::string png = read(d + "/" + frame); write(d + "/" + frame, png.substr(0, png.size() / 2)); }},
      {"garbage-frame", "verify", 2, frame, [&](const std::string& d) { write(d + "/" + frame, std::string(300, 'x')); }},
      {"missing-label", "verify", 2, "cameras/left/label/000005.png",
       [&](const std::string& d) { fs::remove(d + "/cameras/left/label/000005.png"); }},
      {"no-odometry", "run", 2, "odometry.csv", [&](const std::string& d) { fs::remove(d + "/odometry.csv"); }},
      {"odometry-cut-mid-line", "run", 2, "odometry.csv",
       [&](const std::string& d) { const std::string t = read(d + "/odometry.csv"); write(d + "/odometry.csv", t.substr(0, t.size() / 2)); }},
      {"odometry-text", "run", 2, "odometry.csv", [&](const std::string& d) { write(d + "/odometry.csv", "timestamp,speed\nnoon,fast\n"); }},
      {"tampered-scenario", "verify", 2, "scenario.yaml",
       [&](const std::string& d) { write(d + "/scenario.yaml", read(d + "/scenario.yaml") + "\n# edited\n"); }},
      {"rig-escaping-name", "run", 2, "name",
       [&](const std::string& d) {
         write(d + "/calibration/rig.yaml", replaceAll(read(d + "/calibration/rig.yaml"), "name: front", "name: ../../front"));
       }},
      {"no-frames-csv", "run", 2, "frames.csv", [&](const std::string& d) { fs::remove(d + "/frames.csv"); }},
      {"edited-frame", "run-verified", 2, frame + ": sha256",
       [&](const std::string& d) { fs::copy_file(d + "/cameras/front/rgb/000004.png", d + "/" + frame, fs::copy_options::overwrite_existing); }},
      {"edited-odometry", "run-verified", 2, "odometry.csv: sha256",
       [&](const std::string& d) { write(d + "/odometry.csv", replaceAll(read(d + "/odometry.csv"), "0.", "1.")); }},
      {"edited-rig", "run-verified", 2, "rig.yaml: sha256",
       [&](const std::string& d) { write(d + "/calibration/rig.yaml", read(d + "/calibration/rig.yaml") + "# edited\n"); }},
      {"files-a-list", "run-verified", 2, "files",
       [&](const std::string& d) {
         const size_t at = manifest.find("\"files\"");
         const size_t end = manifest.find('}', at);
         write(d + "/manifest.json", manifest.substr(0, at) + "\"files\": [1, 2, 3]" + manifest.substr(end + 1));
       }},
      {"files-one-unlisted", "run-verified", 2, "cameras/rear/label/000002.png",
       [&](const std::string& d) {
         const size_t at = manifest.find("\"cameras/rear/label/000002.png\"");
         const size_t end = manifest.find('\n', at);
         write(d + "/manifest.json", manifest.substr(0, at) + "\"x\": \"" + std::string(64, '0') + "\"," + manifest.substr(end));
       }},
      {"cameras-other-order", "run-verified", 2, "cameras",
       [&](const std::string& d) { write(d + "/manifest.json", replaceAll(manifest, "\"front\",", "\"front\", \"spare\",")); }},
      {"no-images", "run", 1, "missing",
       [&](const std::string& d) {
         for (const char* cam : {"front", "rear", "left", "right"})
           for (const auto& e : fs::directory_iterator(d + "/cameras/" + cam + "/rgb")) fs::remove(e.path());
       }},
  };
  for (const Damage& dmg : damages) {
    SCOPED_TRACE(dmg.name);
    const std::string d = root + "/" + dmg.name;
    fs::copy(ds, d, fs::copy_options::recursive);
    dmg.apply(d);
    const std::string run = "run " + d + " --mode feature --frames 0:10 -o " + root + "/out-" + dmg.name;
    const Outcome r = dmg.command == "verify" ? vilivo("dataset verify " + d)
                      : dmg.command == "run"  ? vilivo(run + " --no-verify")
                                              : vilivo(run);
    expectOutcome(dmg.name, r, dmg.exit_code, dmg.fragment);
  }
  fs::remove_all(root);
}

}  // namespace
