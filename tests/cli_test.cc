// The `vilivo` program as a user runs it: exit codes and the messages on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

CliRun vilivo(const std::string& args) {
  const std::string cmd = std::string(VILIVO_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  // A crash (a signal) is never an acceptable answer to bad input.
  EXPECT_TRUE(WIFEXITED(status)) << cmd << " died: " << out;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(CliTest, HelpListsTheSubcommands) {
  const CliRun r = vilivo("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("calib"), std::string::npos);
  EXPECT_EQ(vilivo("calib --help").exit_code, 0);
  EXPECT_NE(vilivo("no-such-command").exit_code, 0);
}

TEST(CliTest, CalibShowPrintsEveryCamera) {
  const CliRun r = vilivo("calib show scenes/rigs/default.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"front", "rear", "left", "right", "radial_poly", "1280x800"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
}

TEST(CliTest, CalibCheckAcceptsTheDefaultRigs) {
  EXPECT_EQ(vilivo("calib check scenes/rigs/default.yaml").exit_code, 0);
  EXPECT_EQ(vilivo("calib check scenes/rigs/default-640x400.yaml").exit_code, 0);
}

TEST(CliTest, CalibCheckRejectsBadFilesWithTheFieldNamed) {
  struct Case {
    const char* file;
    const char* message;
  };
  for (const Case& c : {Case{"bad_quaternion.yaml", "cameras[front].T_B_C.quaternion_xyzw: expected a unit quaternion"},
                        Case{"bad_nan.yaml", "cameras[front].intrinsics.k2: expected a finite number"},
                        Case{"bad_not_monotonic.yaml", "monotonic"},
                        Case{"bad_unknown_model.yaml", "cameras[front].model"},
                        Case{"bad_missing_wheelbase.yaml", "vehicle.wheelbase"},
                        Case{"bad_yaml.yaml", "valid YAML"}}) {
    const CliRun r = vilivo(std::string("calib check tests/data/calib/") + c.file);
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.output;
    EXPECT_NE(r.output.find(std::string("tests/data/calib/") + c.file + ":"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  }
  const CliRun missing = vilivo("calib check no/such/rig.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("no/such/rig.yaml"), std::string::npos);
}

TEST(CliTest, CalibCheckFailsARigThatCannotMakeASurroundView) {
  const CliRun r = vilivo("calib check tests/data/calib/sky_left_camera.yaml");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("'left' sees none of the ground"), std::string::npos) << r.output;
}

TEST(CliTest, CalibImportWoodScape) {
  const std::string out = ::testing::TempDir() + "/vilivo_ws_rig.yaml";
  const CliRun r = vilivo("calib import --woodscape tests/data/calib/woodscape_fv.json --vehicle-from "
                       "scenes/rigs/default.yaml -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CliRun show = vilivo("calib show " + out);
  EXPECT_EQ(show.exit_code, 0);
  EXPECT_NE(show.output.find("1280x966"), std::string::npos) << show.output;
  std::remove(out.c_str());
}

}  // namespace
