// Faults on real `vilivo` processes: a run killed with SIGKILL and resumed, a full disk (a small
// tmpfs in a private mount namespace), two writers at once. Each ends byte-identical to an
// uninterrupted run or with a clear error, never with a dataset marked complete that is not.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include "vilivo/core/file_io.h"

namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = vilivo::readFile(e.path().string());
  return out;
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

size_t countFiles(const fs::path& dir) {
  size_t n = 0;
  std::error_code ec;
  if (!fs::exists(dir)) return 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    n += it->is_regular_file();
  return n;
}

// A scratch folder with a two-metre garage scenario in it.
class DatasetFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::path(::testing::TempDir()) / ("dataset_faults_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    const std::string cwd = fs::current_path().string();
    scenario = (root / "tiny.yaml").string();
    vilivo::writeFileAtomic(scenario, "scene: " + cwd + "/scenes/indoor-garage.glb\nrig: " + cwd +
                                          "/scenes/rigs/default-640x400.yaml\nseed: 9\nrates: {camera_hz: 12}\n"
                                          "limits: {accel: 0.8, decel: 0.8, lateral_accel: 1}\nspeed: {max: 0.8}\n"
                                          "start: {x: -10, y: 0, yaw_deg: 0}\npath:\n  - straight: 2.0\n");
  }
  void TearDown() override { fs::remove_all(root); }

  std::vector<std::string> args(const fs::path& out) const {
    return {cli, "sim", scenario, "-o", out.string(), "--resolution", "160x100", "--threads", "2"};
  }
  std::string command(const fs::path& out) const {
    std::string c;
    for (const std::string& a : args(out)) c += a + " ";
    return c;
  }
  // An uninterrupted render, for comparison.
  std::map<std::string, std::string> whole() {
    const int s = waitFor(spawn(args(root / "whole")));
    EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0);
    EXPECT_TRUE(fs::exists(root / "whole" / "manifest.json"));
    return readTree(root / "whole");
  }
  static void expectSameTree(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
    EXPECT_EQ(a.size(), b.size());
    for (const auto& [rel, bytes] : a) {
      auto it = b.find(rel);
      ASSERT_NE(it, b.end()) << rel;
      EXPECT_TRUE(it->second == bytes) << rel << " differs";
    }
  }

  fs::path root;
  std::string scenario;
  const std::string cli = VILIVO_CLI;
};

TEST_F(DatasetFaults, KilledRunResumesByteIdentical) {
  const auto expected = whole();
  const size_t total = countFiles(root / "whole");
  // Killed after some frames (the 5 fixed files, then 9 files a frame).
  const pid_t pid = spawn(args(root / "killed"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (countFiles(root / "killed") < 5 + 9 * 6 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  const int s1 = waitFor(pid);
  ASSERT_TRUE(WIFSIGNALED(s1)) << "the run ended before it could be killed; make the scenario longer";
  EXPECT_FALSE(fs::exists(root / "killed" / "manifest.json"));
  EXPECT_LT(countFiles(root / "killed"), total);
  // Resumed.
  const int s2 = waitFor(spawn(args(root / "killed")));
  ASSERT_TRUE(WIFEXITED(s2) && WEXITSTATUS(s2) == 0);
  expectSameTree(expected, readTree(root / "killed"));
  // Run again on a complete dataset: nothing changes.
  const int s3 = waitFor(spawn(args(root / "killed")));
  EXPECT_TRUE(WIFEXITED(s3) && WEXITSTATUS(s3) == 0);
  EXPECT_TRUE(readTree(root / "killed") == expected);
}

// A disk that fills up mid-render, and outputs of run and eval on a full disk: each command exits
// 2 naming the file it could not write ("No space left on device"), no manifest is written, and
// the render resumed on a larger disk equals an uninterrupted one. The small disk is a tmpfs
// mounted in a private user and mount namespace (unshare -rm), so the test needs no privileges;
// where the kernel allows no user namespaces it is skipped, saying so.
TEST_F(DatasetFaults, AFullDiskFailsCleanlyAndTheResumeIsByteIdentical) {
  if (std::system("unshare -rm true >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "unshare -rm (user and mount namespaces) is not available here";
  const auto expected = whole();
  const fs::path disk = root / "disk", kept = root / "kept", log = root / "log.txt";
  fs::create_directories(disk);
  const std::string d = disk.string();
  const std::string script =
      "mount -t tmpfs -o size=400k tmpfs " + d + " || exit 90\n" +
      command(disk / "ds") + " >/dev/null 2>" + d + "/../sim1.txt; echo \"sim $?\"\n" +
      "test -e " + d + "/ds/manifest.json && echo 'manifest written'\n" +
      "mkdir -p " + d + "/ds/fill && cat /dev/zero > " + d + "/ds/fill/zeros 2>/dev/null\n" +
      cli + " run " + root.string() + "/whole --mode feature -o " + d + "/run >/dev/null 2>" + d + "/../run.txt; echo \"run $?\"\n" +
      cli + " eval --gt " + root.string() + "/whole/groundtruth.tum --est " + root.string() +
      "/whole/groundtruth.tum -o " + d + "/m.json >/dev/null 2>" + d + "/../eval.txt; echo \"eval $?\"\n" +
      "rm -rf " + d + "/ds/fill " + d + "/run\n" +
      "mount -o remount,size=64m " + d + " || exit 91\n" +
      command(disk / "ds") + " >/dev/null 2>&1; echo \"resume $?\"\n" +
      "cp -a " + d + "/ds " + kept.string() + "\n";
  vilivo::writeFileAtomic((root / "fault.sh").string(), script);
  ASSERT_EQ(std::system(("unshare -rm sh " + (root / "fault.sh").string() + " > " + log.string() + " 2>&1").c_str()), 0)
      << vilivo::readFile(log.string());
  const std::string out = vilivo::readFile(log.string());
  EXPECT_NE(out.find("sim 2"), std::string::npos) << out;
  EXPECT_EQ(out.find("manifest written"), std::string::npos) << out;
  EXPECT_NE(out.find("run 2"), std::string::npos) << out;
  EXPECT_NE(out.find("eval 2"), std::string::npos) << out;
  EXPECT_NE(out.find("resume 0"), std::string::npos) << out;
  for (const char* name : {"sim1.txt", "run.txt", "eval.txt"}) {
    const std::string msg = vilivo::readFile((root / name).string());
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << name << ": " << msg;
    EXPECT_EQ(msg.find("internal error"), std::string::npos) << name << ": " << msg;
  }
  expectSameTree(expected, readTree(kept));
}

// Two writers into one folder: the second, started while the first holds the lock, is refused
// naming the first's pid and writes nothing; the first completes as if alone. A writer into
// another folder at the same time is not held up.
TEST_F(DatasetFaults, ASecondWriterIsRefusedWithTheHoldersPid) {
  const auto expected = whole();
  const fs::path ds = root / "ds", other = root / "other";
  const pid_t first = spawn(args(ds));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(ds / ".vilivo-sim.lock") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(fs::exists(ds / ".vilivo-sim.lock"));
  const std::string log = (root / "second.txt").string();
  const int second = std::system((command(ds) + " >/dev/null 2>" + log).c_str());
  const pid_t beside = spawn(args(other));
  const int s1 = waitFor(first), s3 = waitFor(beside);
  if (fs::exists(ds / "manifest.json") && WIFEXITED(second) && WEXITSTATUS(second) == 0)
    GTEST_SKIP() << "the first writer finished before the second started; nothing was concurrent";
  EXPECT_TRUE(WIFEXITED(second) && WEXITSTATUS(second) == 2) << vilivo::readFile(log);
  EXPECT_NE(vilivo::readFile(log).find("locked by pid " + std::to_string(first)), std::string::npos)
      << vilivo::readFile(log);
  ASSERT_TRUE(WIFEXITED(s1) && WEXITSTATUS(s1) == 0);
  ASSERT_TRUE(WIFEXITED(s3) && WEXITSTATUS(s3) == 0);
  expectSameTree(expected, readTree(ds));
  expectSameTree(expected, readTree(other));
}

}  // namespace
