#include "vilivo/core/tum.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/core/se3.h"

namespace vilivo {
namespace {

InputError parseError(const std::string& text) {
  std::istringstream in(text);
  try {
    parseTum(in, "traj.tum");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", "", "");
}

TEST(TumTest, WriteReadRoundTrip) {
  Trajectory t;
  for (int i = 0; i < 50; ++i) {
    StampedPose p;
    p.timestamp = 1000.0 + 0.04 * i;
    p.T_W_B = makeIsometry(Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0.1, 0.2, 1).normalized())),
                           {0.3 * i, -0.2 * i, 0.01});
    t.push_back(p);
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vilivo_tum_" + std::to_string(::getpid()) + ".tum")).string();
  writeTum(path, t);
  const Trajectory back = readTum(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp, t[i].timestamp, 1e-9);
    EXPECT_LT((back[i].T_W_B.matrix() - t[i].T_W_B.matrix()).norm(), 1e-8);
  }
}

TEST(TumTest, SkipsCommentsAndBlankLines) {
  std::istringstream in("# timestamp tx ty tz qx qy qz qw\n\n0 1 2 3 0 0 0 1\n  \n1,2,3,4,0,0,0,1\n");
  const Trajectory t = parseTum(in, "x");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].T_W_B.translation(), Eigen::Vector3d(2, 3, 4));
}

TEST(TumTest, ErrorsNameTheLineAndField) {
  InputError e = parseError("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n");
  EXPECT_EQ(e.file(), "traj.tum:2");
  EXPECT_EQ(e.field(), "pose");
  e = parseError("0 0 0 abc 0 0 0 1\n");
  EXPECT_EQ(e.field(), "field 4");
  e = parseError("0 0 nan 0 0 0 0 1\n");
  EXPECT_EQ(e.expected(), "a finite number");
  e = parseError("0 0 0 0 0 0 0 2\n");
  EXPECT_EQ(e.field(), "quaternion");
  e = parseError("5 0 0 0 0 0 0 1\n4 0 0 0 0 0 0 1\n");
  EXPECT_EQ(e.file(), "traj.tum:2");
  EXPECT_EQ(e.field(), "timestamp");
  e = parseError("0 0 0 0 0 0 0 1 9\n");
  EXPECT_EQ(e.field(), "pose");
}

TEST(TumTest, NormalisesNearlyUnitQuaternions) {
  std::istringstream in("0 0 0 0 0 0 0 1.004\n");
  const Trajectory t = parseTum(in, "x");
  EXPECT_LT((t[0].T_W_B.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

}  // namespace
}  // namespace vilivo
