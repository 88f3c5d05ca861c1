// Tests of SceneBuilder: its geometry helpers, and build -> write -> load round trips that must
// give back exactly builder.scene().
#include "sim/scene/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>

#include "sim/scene/gltf_loader.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

namespace fs = std::filesystem;

class SceneBuilderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("scene_builder_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Exact equality of two scenes, field by field, with messages that say where they differ.
void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    SCOPED_TRACE("mesh " + a.meshes[i].name);
    const Mesh &x = a.meshes[i], &y = b.meshes[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.semantic_class, y.semantic_class);
    EXPECT_EQ(x.material, y.material);
    ASSERT_EQ(x.positions.size(), y.positions.size());
    for (size_t k = 0; k < x.positions.size(); ++k)
      ASSERT_LE((x.positions[k] - y.positions[k]).cwiseAbs().maxCoeff(), 1e-6f) << "vertex " << k;
    // Exactly, in fact: the file stores the same floats.
    EXPECT_TRUE(x.positions == y.positions);
    EXPECT_TRUE(x.normals == y.normals);
    EXPECT_TRUE(x.uvs == y.uvs);
    EXPECT_EQ(x.indices, y.indices);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    SCOPED_TRACE("material " + a.materials[i].name);
    const Material &x = a.materials[i], &y = b.materials[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.base_colour, y.base_colour);
    EXPECT_EQ(x.roughness, y.roughness);
    EXPECT_EQ(x.base_colour_texture, y.base_colour_texture);
    EXPECT_EQ(x.wrap_s, y.wrap_s);
    EXPECT_EQ(x.wrap_t, y.wrap_t);
    EXPECT_EQ(x.emissive, y.emissive);
  }
  ASSERT_EQ(a.textures.size(), b.textures.size());
  for (size_t i = 0; i < a.textures.size(); ++i) {
    SCOPED_TRACE("texture " + a.textures[i].name);
    EXPECT_EQ(a.textures[i].name, b.textures[i].name);
    EXPECT_EQ(a.textures[i].width, b.textures[i].width);
    EXPECT_EQ(a.textures[i].height, b.textures[i].height);
    EXPECT_EQ(a.textures[i].channels, b.textures[i].channels);
    EXPECT_EQ(a.textures[i].pixels, b.textures[i].pixels);  // byte-equal
  }
  ASSERT_EQ(a.suns.size(), b.suns.size());
  for (size_t i = 0; i < a.suns.size(); ++i) {
    EXPECT_EQ(a.suns[i].direction_to_light, b.suns[i].direction_to_light);
    EXPECT_EQ(a.suns[i].irradiance, b.suns[i].irradiance);
  }
  ASSERT_EQ(a.lamps.size(), b.lamps.size());
  for (size_t i = 0; i < a.lamps.size(); ++i) {
    EXPECT_EQ(a.lamps[i].position, b.lamps[i].position);
    EXPECT_EQ(a.lamps[i].intensity, b.lamps[i].intensity);
    EXPECT_EQ(a.lamps[i].range, b.lamps[i].range);
  }
  EXPECT_EQ(a.sky_zenith, b.sky_zenith);
  EXPECT_EQ(a.sky_horizon, b.sky_horizon);
  EXPECT_EQ(a.ambient, b.ambient);
}

std::vector<uint8_t> noisePixels(int w, int h, int c, uint32_t seed) {
  std::vector<uint8_t> px(static_cast<size_t>(w * h * c));
  for (uint8_t& p : px) {
    seed = seed * 1664525u + 1013904223u;
    p = static_cast<uint8_t>(seed >> 24);
  }
  return px;
}

// A scene with something of every kind.
SceneBuilder everything() {
  SceneBuilder b("everything");
  int rgb = b.addTexture("asphalt", 16, 8, 3, noisePixels(16, 8, 3, 1));
  int rgba = b.addTexture("decal", 5, 7, 4, noisePixels(5, 7, 4, 2));
  int grey = b.addTexture("concrete", 9, 4, 1, noisePixels(9, 4, 1, 3));
  cv::Mat bgr(3, 4, CV_8UC3, cv::Scalar(10, 20, 30));  // B G R
  int from_mat = b.addTexture("from_mat", bgr);
  b.addTexture("unused", 2, 2, 3, noisePixels(2, 2, 3, 4));  // no material: left out

  Material ground;
  ground.name = "ground";
  ground.base_colour = Eigen::Vector3f(0.3f, 0.31f, 0.32f);
  ground.base_colour_texture = rgb;
  ground.wrap_s = WrapMode::kRepeat;
  ground.wrap_t = WrapMode::kMirroredRepeat;
  int m_ground = b.addMaterial(ground);
  Material decal = ground;
  decal.name = "decal";
  decal.base_colour_texture = rgba;
  decal.wrap_s = WrapMode::kClampToEdge;
  decal.wrap_t = WrapMode::kClampToEdge;
  int m_decal = b.addMaterial(decal);
  int m_grey = b.addMaterial("concrete", {0.7f, 0.7f, 0.7f}, grey);
  int m_mat = b.addMaterial("mat", {1, 1, 1}, from_mat);
  int m_lamp = b.addMaterial("lamp", {1, 1, 1}, -1, {12.5f, 11.0f, 0.3f});  // emissive > 1
  int m_dim = b.addMaterial("dim_glow", {0.2f, 0.2f, 0.2f}, -1, {0.5f, 0.25f, 0.0f});
  Material glass;
  glass.name = "glass";
  glass.base_colour = Eigen::Vector3f(0.03f, 0.035f, 0.04f);
  glass.roughness = 0.0f;
  int m_glass = b.addMaterial(glass);

  b.addGroundQuad("ground", {-20, -10}, {30, 15}, 0.0f, SemanticClass::kDrivableGround, m_ground,
                  2.5f);
  b.addQuad("marking", {0, 0, 0.005f}, {5, 0, 0.005f}, {5, 0.15f, 0.005f}, {0, 0.15f, 0.005f},
            SemanticClass::kLaneMarking, m_decal);
  b.addBox("pillar", {3, 4, 1.5f}, {0.5f, 0.6f, 3}, 0.3f, SemanticClass::kPillar, m_grey, 0.5f);
  b.addBox("car", {-5, 2, 0.75f}, {4.5f, 1.8f, 1.5f}, -1.1f, SemanticClass::kVehicle, -1);
  b.addBox("lamp_housing", {0, 0, 2.9f}, {0.3f, 0.3f, 0.05f}, 0, SemanticClass::kCeiling, m_lamp);
  b.addBox("glow", {1, 1, 1}, {1, 1, 1}, 0, SemanticClass::kOtherObstacle, m_dim);
  // A general mesh with a mirroring, scaling transform and no normals or uvs.
  Eigen::Affine3f mirror = Eigen::Translation3f(7, -3, 0.25f) * Eigen::Scaling(-1.5f, 2.0f, 0.5f);
  b.addMesh("wall_piece", SemanticClass::kWall, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {},
            {}, {0, 1, 2, 0, 1, 3}, m_mat, mirror);
  b.addMesh("", SemanticClass::kVegetation, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
            {{0, 0, 2}, {0, 0, 1}, {0, 0.6f, 0.8f}}, {{0, 0}, {1, 0}, {0, 1}}, {0, 1, 2}, -1);
  b.addBox("window", {-5, 2, 1.8f}, {2.0f, 1.5f, 0.6f}, -1.1f, SemanticClass::kVehicle, m_glass);
  b.addSun(Eigen::Vector3f(0.3f, -0.4f, 0.8f), Eigen::Vector3f(900, 850, 700));
  b.addSun(Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(1, 1, 1));  // from below: antiparallel case
  b.addLamp({0, 0, 2.85f}, {40, 38, 30}, 15.0f);
  b.addLamp({10, 5, 2.85f}, {0.1f, 0.2f, 0.05f});
  b.setSky({0.05f, 0.1f, 0.3f}, {0.4f, 0.45f, 0.5f}, {0.02f, 0.02f, 0.025f});
  b.setDefaultClass(SemanticClass::kOtherObstacle);
  return b;
}

TEST_F(SceneBuilderTest, RoundTripGltfEqualsScene) {
  SceneBuilder b = everything();
  const std::string p = path("everything.gltf");
  b.write(p);
  EXPECT_TRUE(fs::exists(path("everything.bin")));
  EXPECT_TRUE(fs::exists(path("everything_0.png")));
  EXPECT_TRUE(fs::exists(path("everything_3.png")));
  EXPECT_FALSE(fs::exists(path("everything_4.png")));  // the unused texture is left out
  Scene loaded = loadGltfScene(p);
  Scene expected = b.scene();
  EXPECT_EQ(expected.textures.size(), 4u);
  expectSameScene(expected, loaded);
}

TEST_F(SceneBuilderTest, RoundTripGlbEqualsScene) {
  SceneBuilder b = everything();
  const std::string p = path("everything.glb");
  b.write(p);
  // One self-contained file.
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  expectSameScene(b.scene(), loadGltfScene(p));
}

TEST_F(SceneBuilderTest, SceneValuesAreTheOnesAskedFor) {
  Scene s = everything().scene();
  ASSERT_EQ(s.textures.size(), 4u);
  EXPECT_EQ(s.textures[2].channels, 3);  // grey stored as RGB
  EXPECT_EQ(s.textures[3].pixels[0], 30);  // BGR cv::Mat -> RGB
  EXPECT_EQ(s.textures[3].pixels[2], 10);
  EXPECT_EQ(s.materials[3].base_colour_texture, 3);
  EXPECT_LT((s.materials[4].emissive - Eigen::Vector3f(12.5f, 11.0f, 0.3f)).norm(), 1e-5f);
  EXPECT_EQ(s.materials[4].roughness, 1.0f);  // rough unless asked for
  EXPECT_EQ(s.materials[6].roughness, 0.0f);
  EXPECT_LT((s.suns[0].direction_to_light - Eigen::Vector3f(0.3f, -0.4f, 0.8f).normalized()).norm(),
            1e-6f);
  EXPECT_LT((s.suns[1].direction_to_light - Eigen::Vector3f(0, 0, -1)).norm(), 1e-6f);
  EXPECT_LT((s.suns[0].irradiance - Eigen::Vector3f(900, 850, 700)).norm(), 1e-3f);
  EXPECT_EQ(s.lamps[0].range, 15.0f);
  EXPECT_EQ(s.meshes[7].name, "nodes[7]/meshes[7]/0");
  EXPECT_EQ(s.meshes[0].name, "ground/ground/0");
  // A non-unit normal is normalised.
  EXPECT_NEAR(s.meshes[7].normals[0].norm(), 1.0f, 1e-6f);
}

TEST(SceneBuilder, BoxIsClosedFacesOutAndIsTurnedByYaw) {
  SceneBuilder b;
  const Eigen::Vector3f c(2, -1, 1), size(4, 2, 2);
  const float yaw = 0.5f;
  b.addBox("box", c, size, yaw, SemanticClass::kVehicle, -1, 1.0f);
  Scene s = b.scene();
  ASSERT_EQ(s.meshes.size(), 1u);
  const Mesh& m = s.meshes[0];
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.indices.size(), 36u);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  double area_weighted = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3f &p0 = m.positions[m.indices[t]], &p1 = m.positions[m.indices[t + 1]],
                          &p2 = m.positions[m.indices[t + 2]];
    Eigen::Vector3f g = (p1 - p0).cross(p2 - p0);
    Eigen::Vector3f centroid = (p0 + p1 + p2) / 3;
    EXPECT_GT(g.dot(centroid - c), 0) << "triangle " << t / 3 << " faces in";
    EXPECT_GT(g.normalized().dot(m.normals[m.indices[t]]), 0.999f);
    area_weighted += g.norm() / 2;
  }
  EXPECT_NEAR(area_weighted, 2 * (4 * 2 + 4 * 2 + 2 * 2), 1e-4);
  for (const Eigen::Vector3f& p : m.positions) {
    Eigen::Vector3f local = R.transpose() * (p - c);
    EXPECT_NEAR(std::abs(local.x()), 2.0f, 1e-5f);
    EXPECT_NEAR(std::abs(local.y()), 1.0f, 1e-5f);
    EXPECT_NEAR(std::abs(local.z()), 1.0f, 1e-5f);
  }
  // uv in metres: the 4 m long side spans u in [0, 4].
  float umax = 0;
  for (const Eigen::Vector2f& uv : m.uvs) umax = std::max(umax, uv.x());
  EXPECT_FLOAT_EQ(umax, 4.0f);
}

TEST(SceneBuilder, GroundQuadFacesUp) {
  SceneBuilder b;
  b.addGroundQuad("g", {-1, -2}, {3, 4}, 0.5f, SemanticClass::kDrivableGround, -1, 2.0f);
  const Scene s = b.scene();
  const Mesh& m = s.meshes[0];
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    Eigen::Vector3f g = (m.positions[m.indices[t + 1]] - m.positions[m.indices[t]])
                            .cross(m.positions[m.indices[t + 2]] - m.positions[m.indices[t]]);
    EXPECT_GT(g.z(), 0);
  }
  EXPECT_EQ(m.positions[2], Eigen::Vector3f(3, 4, 0.5f));
  EXPECT_EQ(m.uvs[2], Eigen::Vector2f(1.5f, -2.0f));
  Eigen::Vector3f lo, hi;
  s.bounds(&lo, &hi);
  EXPECT_EQ(lo, Eigen::Vector3f(-1, -2, 0.5f));
  EXPECT_EQ(hi, Eigen::Vector3f(3, 4, 0.5f));
}

TEST_F(SceneBuilderTest, LargeMeshUsesU32IndicesAndRoundTrips) {
  // 300 x 300 vertices: more than 65535, so the file holds UNSIGNED_INT indices.
  const int n = 300;
  std::vector<Eigen::Vector3f> pos;
  std::vector<uint32_t> idx;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) pos.emplace_back(x * 0.1f, y * 0.1f, 0.01f * ((x * 7 + y) % 5));
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      uint32_t a = static_cast<uint32_t>(y * n + x);
      for (uint32_t i : {a, a + 1, a + n + 1, a, a + n + 1, a + n}) idx.push_back(i);
    }
  SceneBuilder b("grid");
  b.addMesh("grid", SemanticClass::kDrivableGround, pos, {}, {}, idx, -1);
  b.write(path("grid.glb"));
  Scene s = loadGltfScene(path("grid.glb"));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].indices, idx);
  EXPECT_TRUE(s.meshes[0].positions == pos);
}

TEST_F(SceneBuilderTest, HundredThousandTrianglesRoundTrip) {
  // The size of a procedural parking lot: 8000 boxes, 96k triangles.
  SceneBuilder b("lot");
  int m = b.addMaterial("car_paint", {0.6f, 0.1f, 0.1f});
  for (int i = 0; i < 8000; ++i)
    b.addBox("car_" + std::to_string(i), {float(i % 100) * 3, float(i / 100) * 6, 0.75f},
             {4.5f, 1.8f, 1.5f}, 0.01f * i, SemanticClass::kVehicle, m);
  EXPECT_EQ(b.triangleCount(), 96000u);
  b.write(path("lot.glb"));
  Scene s = loadGltfScene(path("lot.glb"));
  EXPECT_EQ(s.triangleCount(), 96000u);
  expectSameScene(b.scene(), s);
}

TEST_F(SceneBuilderTest, WriteErrors) {
  SceneBuilder b;
  b.addGroundQuad("g", {0, 0}, {1, 1}, 0, SemanticClass::kDrivableGround, -1);
  EXPECT_THROW(b.write(path("scene.obj")), InputError);
  EXPECT_THROW(b.write(path("no/such/dir/scene.glb")), InputError);
  EXPECT_THROW(b.write(path("no/such/dir/scene.gltf")), InputError);
}

TEST(SceneBuilder, MisuseIsACheckFailure) {
  SceneBuilder b;
  EXPECT_THROW(b.addTexture("t", 2, 2, 3, std::vector<uint8_t>(5)), std::logic_error);
  EXPECT_THROW(b.addMaterial("m", {1, 1, 1}, 0), std::logic_error);  // no texture 0
  EXPECT_THROW(b.addMesh("m", SemanticClass::kWall, {{0, 0, 0}}, {}, {}, {0, 0, 1}, -1),
               std::logic_error);  // index out of range
}

}  // namespace
}  // namespace vilivo::sim
