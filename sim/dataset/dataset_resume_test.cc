// Kills a real `vilivo sim` run with SIGKILL after some frames, runs it again, and checks that the
// result is byte-identical to an uninterrupted run (and that the killed run left no manifest).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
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

TEST(DatasetResume, KilledRunResumesByteIdentical) {
  const fs::path root = fs::path(::testing::TempDir()) / ("dataset_resume_test_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string cwd = fs::current_path().string();
  const std::string scenario = (root / "tiny.yaml").string();
  vilivo::writeFileAtomic(scenario, "scene: " + cwd + "/scenes/indoor-garage.glb\nrig: " + cwd +
                                        "/scenes/rigs/default-640x400.yaml\nseed: 9\nrates: {camera_hz: 12}\n"
                                        "limits: {accel: 0.8, decel: 0.8, lateral_accel: 1}\nspeed: {max: 0.8}\n"
                                        "start: {x: -10, y: 0, yaw_deg: 0}\npath:\n  - straight: 2.0\n");
  const std::string cli = VILIVO_CLI;
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{cli, "sim", scenario, "-o", out.string(), "--resolution", "160x100", "--threads", "2"};
  };
  // Uninterrupted.
  const int s0 = waitFor(spawn(args(root / "whole")));
  ASSERT_TRUE(WIFEXITED(s0) && WEXITSTATUS(s0) == 0);
  ASSERT_TRUE(fs::exists(root / "whole" / "manifest.json"));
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
  const auto a = readTree(root / "whole"), b = readTree(root / "killed");
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [rel, bytes] : a) {
    auto it = b.find(rel);
    ASSERT_NE(it, b.end()) << rel;
    EXPECT_TRUE(it->second == bytes) << rel << " differs";
  }
  // Run again on a complete dataset: nothing changes.
  const int s3 = waitFor(spawn(args(root / "killed")));
  EXPECT_TRUE(WIFEXITED(s3) && WEXITSTATUS(s3) == 0);
  EXPECT_TRUE(readTree(root / "killed") == a);
  fs::remove_all(root);
}

}  // namespace
