#include "vilivo/core/rig.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "vilivo/core/double_sphere.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/kannala_brandt.h"
#include "vilivo/core/rig_check.h"
#include "vilivo/core/rig_import.h"
#include "vilivo/core/se3.h"

namespace vilivo {
namespace {

const std::string kRig = "scenes/rigs/default.yaml";
const std::string kRigSmall = "scenes/rigs/default-640x400.yaml";
const std::string kData = "tests/data/calib/";
constexpr double kRadPerDeg = M_PI / 180.0;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vilivo_rig_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The error a rig file raises.
InputError loadError(const std::string& path) {
  try {
    loadRig(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << path << " loaded without an error";
  return InputError("", "", "");
}

TEST(RigTest, DefaultRigIsAProductionSurroundViewLayout) {
  const Rig rig = loadRig(kRig);
  ASSERT_EQ(rig.cameras.size(), 4u);
  struct Expect {
    const char* name;
    double yaw_deg, pitch_down_deg;
  };
  for (const Expect& e : {Expect{"front", 0, 23}, Expect{"rear", 180, 30}, Expect{"left", 90, 60},
                          Expect{"right", -90, 60}}) {
    const RigCamera* c = rig.find(e.name);
    ASSERT_NE(c, nullptr) << e.name;
    EXPECT_EQ(c->model->width(), 1280);
    EXPECT_EQ(c->model->height(), 800);
    EXPECT_DOUBLE_EQ(c->model->fovDeg(), 190.0);
    const Eigen::Matrix3d expected = lookDirection(e.yaw_deg * kRadPerDeg, e.pitch_down_deg * kRadPerDeg);
    EXPECT_LT((c->T_B_C.linear() - expected).norm(), 1e-9) << e.name;
  }
  // The front camera at the grille, as on WoodScape's car.
  EXPECT_NEAR(rig.find("front")->T_B_C.translation().x(), 3.75, 1e-9);
  EXPECT_NEAR(rig.find("front")->T_B_C.translation().z(), 0.66, 1e-9);
  EXPECT_NEAR(rig.vehicle.length - rig.vehicle.rear_overhang, 3.75, 1e-9);  // the bumper
  EXPECT_NEAR(rig.vehicle.maxSteeringAngle(), 35.0 * kRadPerDeg, 1e-12);
}

TEST(RigTest, SmallRigIsTheDefaultScaledByHalf) {
  const Rig big = loadRig(kRig);
  const Rig small = loadRig(kRigSmall);
  const Rig scaled = big.scaled(0.5);
  ASSERT_EQ(small.cameras.size(), scaled.cameras.size());
  for (size_t i = 0; i < small.cameras.size(); ++i) {
    EXPECT_EQ(small.cameras[i].model->width(), 640);
    EXPECT_EQ(small.cameras[i].model->height(), 400);
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.1, 0.2, 1.0), Eigen::Vector3d(1.0, -0.3, 0.05)}) {
      Eigen::Vector2d a, b;
      ASSERT_TRUE(small.cameras[i].model->project(d, &a));
      ASSERT_TRUE(scaled.cameras[i].model->project(d, &b));
      EXPECT_LT((a - b).norm(), 1e-6);
    }
  }
}

TEST(RigTest, DefaultRigSeesTheGroundAllAround) {
  for (const std::string& path : {kRig, kRigSmall}) {
    const RigCheckReport r = checkRig(loadRig(path));
    EXPECT_TRUE(r.ok()) << path << ": " << (r.problems.empty() ? "" : r.problems[0]);
    EXPECT_GT(r.coverage_one, 0.99);
    EXPECT_GT(r.coverage_two, 0.5);
  }
}

TEST(RigTest, SaveAndLoadRoundTrip) {
  const Rig rig = loadRig(kRig);
  const std::string path = tempPath("roundtrip.yaml");
  saveRig(path, rig);
  const Rig back = loadRig(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.name, rig.name);
  EXPECT_EQ(back.vehicle.wheelbase, rig.vehicle.wheelbase);
  ASSERT_EQ(back.cameras.size(), rig.cameras.size());
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    EXPECT_EQ(back.cameras[i].name, rig.cameras[i].name);
    EXPECT_EQ(back.cameras[i].model->params(), rig.cameras[i].model->params());
    EXPECT_LT((back.cameras[i].T_B_C.matrix() - rig.cameras[i].T_B_C.matrix()).norm(), 1e-11);
  }
}

struct BadRig {
  const char* file;
  const char* field;      // the field the error names
  const char* expected;   // a part of what it says was expected
};

class BadRigTest : public ::testing::TestWithParam<BadRig> {};

TEST_P(BadRigTest, NamesTheFileLineCameraAndField) {
  const BadRig& b = GetParam();
  const InputError e = loadError(kData + b.file);
  EXPECT_EQ(e.file().rfind(kData + b.file + ":", 0), 0u) << e.what();  // file:line
  EXPECT_EQ(e.field(), b.field) << e.what();
  EXPECT_NE(e.expected().find(b.expected), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadRigTest,
    ::testing::Values(
        BadRig{"bad_quaternion.yaml", "cameras[front].T_B_C.quaternion_xyzw", "unit quaternion"},
        BadRig{"bad_nan.yaml", "cameras[front].intrinsics.k2", "finite"},
        BadRig{"bad_missing_wheelbase.yaml", "vehicle.wheelbase", "a value"},
        BadRig{"bad_unknown_model.yaml", "cameras[front].model", "radial_poly"},
        BadRig{"bad_not_monotonic.yaml", "cameras[front].intrinsics", "monotonic"},
        BadRig{"bad_duplicate_name.yaml", "cameras[front].name", "one camera"},
        BadRig{"bad_unknown_key.yaml", "vehicle.colour", "keys"},
        BadRig{"bad_yaml.yaml", "", "valid YAML"}),
    [](const ::testing::TestParamInfo<BadRig>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

TEST(RigTest, MissingFileIsNamed) {
  const InputError e = loadError("no/such/rig.yaml");
  EXPECT_EQ(e.file(), "no/such/rig.yaml");
}

TEST(RigTest, CheckFindsACameraThatSeesNoGround) {
  const Rig rig = loadRig(kData + "sky_left_camera.yaml");
  const RigCheckReport r = checkRig(rig);
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.coverage_per_camera[2], 0.01);
}

TEST(RigTest, CheckNeedsTheFourCameras) {
  Rig rig = loadRig(kRigSmall);
  rig.cameras.pop_back();
  const RigCheckReport r = checkRig(rig);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems[0].find("'right'"), std::string::npos);
}

TEST(RigImportTest, WoodScapeFrontCamera) {
  const RigCamera c = importWoodScapeCamera(kData + "woodscape_fv.json");
  EXPECT_EQ(c.name, "front");
  EXPECT_EQ(c.model->modelName(), "radial_poly");
  EXPECT_EQ(c.model->width(), 1280);
  EXPECT_EQ(c.model->height(), 966);
  EXPECT_LT((c.T_B_C.translation() - Eigen::Vector3d(3.7484, 0.0, 0.6578)).norm(), 1e-12);
  // Its optical axis looks ahead and 22.9 degrees down.
  const Eigen::Vector3d z = c.T_B_C.linear().col(2);
  EXPECT_NEAR(std::asin(-z.z()) / kRadPerDeg, 22.89, 0.01);
  EXPECT_NEAR(std::atan2(z.y(), z.x()) / kRadPerDeg, 0.56, 0.01);
  Eigen::Vector2d px;
  ASSERT_TRUE(c.model->project({1, 0, 1}, &px));
  EXPECT_NEAR(px.x(), 911.196360433, 1e-6);
}

TEST(RigImportTest, WoodScapeErrorsNameTheField) {
  const std::string path = tempPath("ws.json");
  std::string text = readFile(kData + "woodscape_fv.json");
  text.replace(text.find("\"k3\""), 4, "\"kX\"");
  writeFileAtomic(path, text);
  try {
    importWoodScapeCamera(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "intrinsic.k3");
  }
  writeFileAtomic(path, "{ not json");
  EXPECT_THROW(importWoodScapeCamera(path), InputError);
  std::filesystem::remove(path);
}

TEST(RigImportTest, KalibrCamchainRoundTrip) {
  Rig rig;
  rig.name = "kalibr";
  RigCamera a, b;
  a.name = "front";
  a.model = std::make_shared<KannalaBrandt>(
      640, 400, 190.0, KannalaBrandt::Intrinsics{180, 181, 318.7, 201.3, 0.05, -0.01, 0.002, -0.0002});
  a.T_B_C = makeIsometry(Eigen::Quaterniond(lookDirection(0.1, 0.4)), {3.7, 0.1, 0.6});
  b.name = "left";
  b.model = std::make_shared<DoubleSphere>(640, 480, 190.0,
                                           DoubleSphere::Intrinsics{156, 155, 319.5, 239.5, -0.18, 0.59});
  b.T_B_C = makeIsometry(Eigen::Quaterniond(lookDirection(1.5, 1.0)), {2.0, 0.9, 1.0});
  rig.cameras = {a, b};
  const Eigen::Isometry3d T_B_I = makeIsometry(Eigen::Quaterniond(lookDirection(0.3, 0.0)), {1.0, 0.0, 0.5});
  const std::string path = tempPath("camchain.yaml");
  writeFileAtomic(path, formatKalibrCamchain(rig, T_B_I));
  const std::vector<RigCamera> back = importKalibrCamchain(path, T_B_I, 190.0, {"front", "left"});
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].name, rig.cameras[i].name);
    EXPECT_EQ(back[i].model->modelName(), rig.cameras[i].model->modelName());
    EXPECT_LT((back[i].T_B_C.matrix() - rig.cameras[i].T_B_C.matrix()).norm(), 1e-9);
    EXPECT_EQ(back[i].model->params(), rig.cameras[i].model->params());
  }
}

TEST(RigImportTest, KalibrChainWithoutImu) {
  const std::string path = tempPath("chain.yaml");
  writeFileAtomic(path,
                  "cam0:\n  camera_model: pinhole\n  distortion_model: equidistant\n"
                  "  distortion_coeffs: [0.01, 0.0, 0.0, 0.0]\n  intrinsics: [200, 200, 320, 200]\n"
                  "  resolution: [640, 400]\n"
                  "cam1:\n  camera_model: pinhole\n  distortion_model: none\n"
                  "  intrinsics: [300, 300, 320, 200]\n  resolution: [640, 400]\n"
                  "  T_cn_cnm1:\n  - [1, 0, 0, -0.5]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n");
  const auto cams = importKalibrCamchain(path, Eigen::Isometry3d::Identity());
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].model->modelName(), "kannala_brandt");
  EXPECT_EQ(cams[1].model->modelName(), "pinhole");
  // p_C1 = p_C0 - 0.5 x, so cam1 sits at +0.5 x in cam0 (= B here).
  EXPECT_LT((cams[1].T_B_C.translation() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  writeFileAtomic(path, "cam0:\n  camera_model: omni\n  resolution: [640, 400]\n");
  try {
    importKalibrCamchain(path, Eigen::Isometry3d::Identity());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "cam0.camera_model");
  }
  std::filesystem::remove(path);
}

// A camera's name becomes the dataset's cameras/<name>/ folders: one that climbs out is refused.
TEST(RigTest, ACameraNameThatIsNotAFileNameIsRefused) {
  std::ifstream in(kRigSmall);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("name: front");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "name: ../../../x");
  const std::string path = tempPath("climbing_camera.yaml");
  std::ofstream(path) << text;
  const InputError e = loadError(path);
  EXPECT_EQ(e.field(), "cameras[0].name");
  EXPECT_NE(std::string(e.what()).find("'../../../x'"), std::string::npos) << e.what();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vilivo
