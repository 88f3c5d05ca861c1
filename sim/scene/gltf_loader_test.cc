// Tests of loadGltfScene on the hand-made fixtures of tests/data/gltf (make_fixtures.py says how
// they are built) and on broken variants of them made here.
#include "sim/scene/gltf_loader.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kData = "tests/data/gltf/";

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

json readJson(const std::string& name) { return json::parse(readText(kData + name)); }

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    uint32_t v = (uint32_t(uint8_t(in[i])) << 16) | (uint32_t(uint8_t(in[i + 1])) << 8) |
                 uint8_t(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i + 1 == in.size()) {
    uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    uint32_t v = (uint32_t(uint8_t(in[i])) << 16) | (uint32_t(uint8_t(in[i + 1])) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

template <typename T>
std::string bytesOf(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// A one-triangle glTF whose buffer holds `positions` (float VEC3) then `indices` (u16).
json triangleDoc(const std::vector<float>& positions, const std::vector<uint16_t>& indices) {
  std::string buf = bytesOf(positions);
  const size_t pos_bytes = buf.size();
  buf += bytesOf(indices);
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"name", "tri_node"}, {"mesh", 0}, {"extras", {{"vilivo_class", "wall"}}}}}},
      {"meshes",
       {{{"name", "tri_mesh"},
         {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"buffers",
       {{{"byteLength", buf.size()},
         {"uri", "data:application/octet-stream;base64," + base64(buf)}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pos_bytes}},
        {{"buffer", 0}, {"byteOffset", pos_bytes}, {"byteLength", buf.size() - pos_bytes}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size() / 3},
         {"type", "VEC3"}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()},
         {"type", "SCALAR"}}}}};
  return doc;
}

class GltfLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("gltf_loader_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const json& doc) {
    std::string p = (dir_ / name).string();
    writeBytes(p, doc.dump());
    return p;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Loads and expects an InputError whose message contains every one of `parts` (and the file).
  void expectError(const std::string& file, const std::vector<std::string>& parts) {
    try {
      Scene s = loadGltfScene(file);
      ADD_FAILURE() << file << ": loaded " << s.meshes.size() << " meshes, expected an error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file), std::string::npos) << msg;
      for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p
                                                                                    << "' not in: " << msg;
    }
  }

  fs::path dir_;
};

void expectNear(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float tol = 1e-5f) {
  EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

// ---- good input ---------------------------------------------------------------------------

TEST(GltfLoader, IndexTypesU8U16U32GiveTheSameQuad) {
  for (const char* tag : {"u8", "u16", "u32"}) {
    SCOPED_TRACE(tag);
    Scene s = loadGltfScene(kData + "indices_" + tag + ".gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.name, std::string("floor/quad_") + tag + "/0");
    EXPECT_EQ(m.semantic_class, SemanticClass::kDrivableGround);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    ASSERT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.positions[2], Eigen::Vector3f(1, 1, 0));
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(m.uvs.empty());
    EXPECT_EQ(m.material, -1);
    EXPECT_EQ(s.name, std::string("indices_") + tag);  // no scene name: the file's stem
  }
}

TEST(GltfLoader, HierarchyComposesTrsAndMatrixAndMirrors) {
  Scene s = loadGltfScene(kData + "hierarchy.gltf");
  EXPECT_EQ(s.name, "hierarchy");
  ASSERT_EQ(s.meshes.size(), 2u);
  // parent: T(10,0,0) Rz(90) S(2); child: T(1,0,0). Worked by hand in make_fixtures.py terms.
  const Mesh& child = s.meshes[0];
  EXPECT_EQ(child.name, "child/tri/0");
  EXPECT_EQ(child.semantic_class, SemanticClass::kWall);  // inherited from the parent node
  ASSERT_EQ(child.positions.size(), 3u);
  expectNear(child.positions[0], {10, 4, 0});
  expectNear(child.positions[1], {8, 2, 0});
  expectNear(child.positions[2], {10, 2, 2});
  EXPECT_EQ(child.indices, (std::vector<uint32_t>{0, 1, 2}));
  ASSERT_EQ(child.normals.size(), 3u);
  for (const auto& n : child.normals) expectNear(n, {0, 0, 1}, 1e-6f);  // scale 2 renormalised
  ASSERT_EQ(child.uvs.size(), 3u);
  EXPECT_EQ(child.uvs[1], Eigen::Vector2f(1, 0));  // normalized u16 65535 -> 1
  EXPECT_EQ(child.uvs[2], Eigen::Vector2f(0, 1));

  const Mesh& mirror = s.meshes[1];
  EXPECT_EQ(mirror.name, "mirror/tri/0");
  EXPECT_EQ(mirror.semantic_class, SemanticClass::kPillar);  // its own class overrides
  expectNear(mirror.positions[0], {10, 0, 0});
  expectNear(mirror.positions[1], {8, 2, 0});
  expectNear(mirror.positions[2], {10, 2, 2});
  EXPECT_EQ(mirror.indices, (std::vector<uint32_t>{0, 2, 1}));  // det < 0: winding flipped
  // The flipped winding keeps the front face (counter-clockwise) on the side the normals point to;
  // without the flip the mirrored triangle would face away from its normals.
  for (const Mesh* m : {&child, &mirror}) {
    const auto& p = m->positions;
    const auto& i = m->indices;
    Eigen::Vector3f g = (p[i[1]] - p[i[0]]).cross(p[i[2]] - p[i[0]]);
    EXPECT_GT(g.dot(m->normals[0]), 0) << m->name;
  }
}

TEST(GltfLoader, MaterialsTexturesLightsClassesAndSky) {
  Scene s = loadGltfScene(kData + "materials.gltf");
  EXPECT_EQ(s.name, "materials");
  ASSERT_EQ(s.meshes.size(), 4u);
  EXPECT_EQ(s.meshes[0].semantic_class, SemanticClass::kDrivableGround);  // mesh extras
  EXPECT_EQ(s.meshes[1].semantic_class, SemanticClass::kLaneMarking);     // material extras
  EXPECT_EQ(s.meshes[2].semantic_class, SemanticClass::kOtherObstacle);   // scene default
  EXPECT_EQ(s.meshes[3].semantic_class, SemanticClass::kOtherObstacle);   // no material
  EXPECT_EQ(s.meshes[3].material, -1);
  expectNear(s.meshes[1].positions[2], {1, 1, 0.01f}, 1e-7f);
  EXPECT_EQ(s.meshes[0].uvs[2], Eigen::Vector2f(1, 1));

  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "asphalt");
  EXPECT_EQ(s.materials[0].base_colour, Eigen::Vector3f(0.5f, 0.25f, 0.125f));
  EXPECT_EQ(s.materials[0].base_colour_texture, 0);
  EXPECT_EQ(s.materials[0].wrap_s, WrapMode::kClampToEdge);
  EXPECT_EQ(s.materials[0].wrap_t, WrapMode::kMirroredRepeat);
  EXPECT_EQ(s.materials[1].base_colour, Eigen::Vector3f(1, 1, 1));
  EXPECT_EQ(s.materials[1].base_colour_texture, 1);
  EXPECT_EQ(s.materials[1].wrap_s, WrapMode::kRepeat);
  EXPECT_EQ(s.materials[2].base_colour_texture, -1);
  EXPECT_EQ(s.materials[2].emissive, Eigen::Vector3f(4, 2, 0));  // factor * emissive_strength

  ASSERT_EQ(s.textures.size(), 2u);
  EXPECT_EQ(s.textures[0].name, "grey");
  EXPECT_EQ(s.textures[0].channels, 3);  // grey expanded to RGB
  EXPECT_EQ(s.textures[0].pixels,
            (std::vector<uint8_t>{0, 0, 0, 85, 85, 85, 170, 170, 170, 255, 255, 255}));
  EXPECT_EQ(s.textures[1].channels, 4);
  EXPECT_EQ(s.textures[1].width, 2);
  EXPECT_EQ(s.textures[1].height, 1);
  EXPECT_EQ(s.textures[1].pixels, (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 128}));

  ASSERT_EQ(s.suns.size(), 1u);
  expectNear(s.suns[0].direction_to_light, {0, -1, 0}, 1e-6f);  // Rx(90) turns -z to +y
  expectNear(s.suns[0].irradiance, {800, 400, 200}, 1e-3f);
  ASSERT_EQ(s.lamps.size(), 1u);
  EXPECT_EQ(s.lamps[0].position, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(s.lamps[0].intensity, Eigen::Vector3f(50, 50, 50));
  EXPECT_EQ(s.lamps[0].range, 12.0f);

  EXPECT_EQ(s.sky_zenith, Eigen::Vector3f(0.1f, 0.2f, 0.5f));
  EXPECT_EQ(s.sky_horizon, Eigen::Vector3f(0.4f, 0.5f, 0.6f));
  EXPECT_EQ(s.ambient, Eigen::Vector3f(0.01f, 0.02f, 0.03f));
}

TEST(GltfLoader, TriangleStripAndFanAreConverted) {
  Scene s = loadGltfScene(kData + "modes.gltf");
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].indices, (std::vector<uint32_t>{0, 1, 3, 1, 2, 3}));  // strip 0 1 3 2
  EXPECT_EQ(s.meshes[1].indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0}));  // fan, no indices
  EXPECT_EQ(s.meshes[1].semantic_class, SemanticClass::kCurb);
}

// A .glb that SceneBuilder wrote (kept as a file: older scene files must keep loading; also a
// fuzzing seed). Made by a SceneBuilder with a textured floor, two boxes, a sun and a lamp.
TEST(GltfLoader, CommittedBuilderGlbStillLoads) {
  Scene s = loadGltfScene(kData + "builder_garage.glb");
  EXPECT_EQ(s.name, "seed_garage");
  ASSERT_EQ(s.meshes.size(), 3u);
  EXPECT_EQ(s.triangleCount(), 26u);
  EXPECT_EQ(s.meshes[0].name, "floor/floor/0");
  EXPECT_EQ(s.meshes[0].semantic_class, SemanticClass::kDrivableGround);
  EXPECT_EQ(s.meshes[1].semantic_class, SemanticClass::kPillar);
  EXPECT_EQ(s.meshes[2].semantic_class, SemanticClass::kCeiling);
  ASSERT_EQ(s.textures.size(), 1u);
  ASSERT_EQ(s.textures[0].pixels.size(), 8u * 8u * 3u);
  for (size_t i = 0; i < s.textures[0].pixels.size(); ++i)
    ASSERT_EQ(s.textures[0].pixels[i], static_cast<uint8_t>((i * 37) & 0xff)) << i;
  EXPECT_EQ(s.materials[0].wrap_t, WrapMode::kMirroredRepeat);
  EXPECT_EQ(s.materials[1].emissive, Eigen::Vector3f(20, 20, 18));
  ASSERT_EQ(s.suns.size(), 1u);
  expectNear(s.suns[0].direction_to_light, Eigen::Vector3f(0.2f, 0.3f, 0.9f).normalized(), 1e-6f);
  ASSERT_EQ(s.lamps.size(), 1u);
  EXPECT_EQ(s.lamps[0].position, Eigen::Vector3f(0, 0, 2.9f));
  EXPECT_EQ(s.lamps[0].range, 10.0f);
}

TEST_F(GltfLoaderTest, SixteenBitPngIsReducedToEightBits) {
  cv::Mat img(1, 2, CV_16UC1);
  img.at<uint16_t>(0, 0) = 0x1234;
  img.at<uint16_t>(0, 1) = 0xFF00;
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", img, png));
  writeBytes(path("deep.png"), bytesOf(png));
  json doc = readJson("materials.gltf");
  doc["images"][0] = {{"name", "deep"}, {"uri", "deep.png"}};
  Scene s = loadGltfScene(write("deep.gltf", doc));
  ASSERT_EQ(s.textures.size(), 2u);
  EXPECT_EQ(s.textures[0].width, 2);
  EXPECT_EQ(s.textures[0].pixels, (std::vector<uint8_t>{0x12, 0x12, 0x12, 0xFF, 0xFF, 0xFF}));
}

// ---- bad input ----------------------------------------------------------------------------

// A scene reads only from its own folder: a buffer or image URI that climbs out of it (or is
// absolute) is refused with the URI named, even where the file exists.
TEST_F(GltfLoaderTest, UrisOutsideTheScenesFolderAreRefused) {
  const json doc = triangleDoc({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  fs::create_directories(dir_ / "scene");
  // The buffer's bytes beside the scene's folder, and a copy inside it.
  json outside = doc, inside = doc, absolute = doc;
  const std::string bytes = bytesOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}) + bytesOf(std::vector<uint16_t>{0, 1, 2});
  writeBytes((dir_ / "tri.bin").string(), bytes);
  writeBytes((dir_ / "scene" / "tri.bin").string(), bytes);
  outside["buffers"][0]["uri"] = "../tri.bin";
  inside["buffers"][0]["uri"] = "tri.bin";
  absolute["buffers"][0]["uri"] = (dir_ / "tri.bin").string();
  EXPECT_EQ(loadGltfScene(write("scene/inside.gltf", inside)).triangleCount(), 1u);
  expectError(write("scene/outside.gltf", outside), {"uri", "inside the scene's folder", "tri.bin"});
  // An absolute URI is taken inside the folder by tinygltf (joined to it), so it is not found there.
  expectError(write("scene/absolute.gltf", absolute), {"tri.bin", "not found"});
}

TEST_F(GltfLoaderTest, MissingFile) { expectError(path("nothing_here.gltf"), {"cannot open"}); }

TEST_F(GltfLoaderTest, MalformedJson) {
  writeBytes(path("bad.gltf"), "{ \"asset\": {\"version\": \"2.0\"}, \"nodes\": [ ");
  expectError(path("bad.gltf"), {"tinygltf"});
}

TEST_F(GltfLoaderTest, MalformedGlb) {
  // A 12-byte header claiming 65535 bytes, then a JSON chunk claiming 16 bytes of which 4 follow.
  static const char kBytes[] = "glTF\x02\0\0\0\xff\xff\0\0\x10\0\0\0JSON{}}}";
  std::string glb(kBytes, sizeof kBytes - 1);
  writeBytes(path("bad.glb"), glb);
  expectError(path("bad.glb"), {"glb", "tinygltf"});
}

TEST_F(GltfLoaderTest, MissingBufferFile) {
  json doc = readJson("indices_u16.gltf");
  doc["buffers"][0]["uri"] = "gone.bin";
  expectError(write("nobuf.gltf", doc), {"gone.bin"});
}

TEST_F(GltfLoaderTest, MissingTextureFileNamesImageAndMaterial) {
  json doc = readJson("materials.gltf");
  doc["images"][0] = {{"name", "grey"}, {"uri", "nowhere.png"}};
  expectError(write("notex.gltf", doc), {"image 'grey'", "nowhere.png", "material 'asphalt'"});
}

TEST_F(GltfLoaderTest, TextureThatIsNotAnImage) {
  writeBytes(path("fake.png"), "this is not a PNG file at all");
  json doc = readJson("materials.gltf");
  doc["images"][1] = {{"name", "fake"}, {"uri", "fake.png"}};
  expectError(write("fake.gltf", doc), {"image 'fake'", "material 'paint'", "PNG or JPEG"});
}

TEST_F(GltfLoaderTest, UnsupportedPrimitiveMode) {
  json doc = readJson("materials.gltf");
  doc["meshes"][0]["primitives"][0]["mode"] = 1;  // LINES
  expectError(write("lines.gltf", doc),
              {"node 'ground'", "mesh 'ground_mesh'", "primitive 0", "mode", "found 1"});
}

TEST_F(GltfLoaderTest, TrianglesNeedWholeTriangles) {
  json doc = readJson("modes.gltf");
  doc["meshes"][0]["primitives"][0]["mode"] = 4;  // 4 indices as TRIANGLES
  expectError(write("partial.gltf", doc), {"mesh 'modes'", "multiple of 3"});
}

TEST_F(GltfLoaderTest, IndexOutOfRange) {
  json doc = triangleDoc({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 3});
  expectError(write("index.gltf", doc), {"mesh 'tri_mesh'", "indices", "found 3"});
}

TEST_F(GltfLoaderTest, NanPosition) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  json doc = triangleDoc({0, 0, 0, 1, nan, 0, 0, 1, 0}, {0, 1, 2});
  expectError(write("nan.gltf", doc), {"node 'tri_node'", "mesh 'tri_mesh'", "POSITION", "vertex 1"});
}

TEST_F(GltfLoaderTest, AccessorPastItsBufferView) {
  json doc = triangleDoc({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  doc["accessors"][0]["count"] = 4;
  expectError(write("count.gltf", doc), {"mesh 'tri_mesh'", "POSITION", "accessors[0]", "inside"});
  doc["accessors"][0]["count"] = 3;
  doc["accessors"][0]["byteOffset"] = 4;
  expectError(write("offset.gltf", doc), {"accessors[0]", "inside"});
}

TEST_F(GltfLoaderTest, BufferViewPastItsBuffer) {
  json doc = triangleDoc({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  doc["bufferViews"][1]["byteLength"] = 4000;
  expectError(write("view.gltf", doc), {"mesh 'tri_mesh'", "bufferViews[1]"});
}

TEST_F(GltfLoaderTest, EmptyScene) {
  json doc = readJson("materials.gltf");
  doc["scenes"][0]["nodes"] = json::array({3, 4});  // lights only
  expectError(write("empty.gltf", doc), {"at least one triangle"});
}

TEST_F(GltfLoaderTest, MeshWithoutClass) {
  json doc = readJson("materials.gltf");
  doc["scenes"][0]["extras"]["vilivo"].erase("default_class");
  expectError(write("noclass.gltf", doc), {"node 'thing'", "mesh 'thing_mesh'", "semantic class"});
}

TEST_F(GltfLoaderTest, UnknownClassListsTheValidNames) {
  json doc = readJson("materials.gltf");
  doc["nodes"][2]["extras"] = {{"vilivo_class", "road"}};
  expectError(write("road.gltf", doc),
              {"node 'thing'", "'road'", "drivable_ground", "lane_marking", "sky"});
  doc = readJson("materials.gltf");
  doc["scenes"][0]["extras"]["vilivo"]["default_class"] = "tarmac";
  expectError(write("tarmac.gltf", doc), {"default_class", "'tarmac'", "vegetation"});
}

TEST_F(GltfLoaderTest, NodeCycleIsAnErrorNotAHang) {
  json doc = readJson("hierarchy.gltf");
  doc["nodes"][2]["children"] = {0};
  expectError(write("cycle.gltf", doc), {"node 'parent'", "tree"});
}

TEST_F(GltfLoaderTest, SpotLightsAreRejected) {
  json doc = readJson("materials.gltf");
  doc["extensions"]["KHR_lights_punctual"]["lights"][1]["type"] = "spot";
  doc["extensions"]["KHR_lights_punctual"]["lights"][1]["spot"] = {{"outerConeAngle", 0.5}};
  expectError(write("spot.gltf", doc), {"light 'bulb'", "node 'lamp'", "spot"});
}

TEST_F(GltfLoaderTest, SecondTexCoordSetIsRejected) {
  json doc = readJson("materials.gltf");
  doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1;
  expectError(write("texcoord.gltf", doc), {"material 'asphalt'", "texCoord"});
}

TEST_F(GltfLoaderTest, UnsupportedRequiredExtension) {
  json doc = readJson("indices_u8.gltf");
  doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  expectError(write("draco.gltf", doc), {"KHR_draco_mesh_compression"});
}

TEST_F(GltfLoaderTest, BadTransform) {
  json doc = readJson("hierarchy.gltf");
  doc["nodes"][1]["matrix"] = {1, 0, 0};
  expectError(write("matrix.gltf", doc), {"node 'child'", "matrix", "16 numbers"});
}

}  // namespace
}  // namespace vilivo::sim
