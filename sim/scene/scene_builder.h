// Builds a Scene in code and writes it as glTF 2.0 (docs/scene-format.md), so that test scenes
// and the procedural parking lots / garages are ordinary scene files that the loader, Blender or
// any glTF viewer can read.
//
//   SceneBuilder b("garage");
//   int tex = b.addTexture("concrete", cv::imread("concrete.png"));
//   Material floor;  floor.base_colour_texture = tex;
//   int mat = b.addMaterial(floor);
//   b.addGroundQuad("floor", {-20, -20}, {20, 20}, 0.0f, SemanticClass::kDrivableGround, mat, 2.0f);
//   b.addBox("pillar_0", {3, 4, 1.5f}, {0.5f, 0.5f, 3}, 0.0f, SemanticClass::kPillar, -1);
//   b.addLamp({0, 0, 2.9f}, {50, 50, 45});
//   b.setSky({0, 0, 0}, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
//   b.write("garage.glb");              // or "garage.gltf": JSON + garage.bin + PNG files
//   Scene s = b.scene();                // the same Scene loadGltfScene("garage.glb") returns
//
// Everything is stored in world coordinates: a mesh's transform is applied when it is added, and
// the file holds one root node per mesh (and per light) without transforms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace cv {
class Mat;
}

namespace vilivo::sim {

class SceneBuilder {
 public:
  explicit SceneBuilder(std::string name = "scene");

  // An 8-bit texture, row-major, top row first, `channels` 1 (grey, stored as RGB), 3 (RGB) or
  // 4 (RGBA). Returns its index for Material::base_colour_texture. Texture names must be unique.
  int addTexture(const std::string& name, int width, int height, int channels,
                 const std::vector<uint8_t>& pixels);
  // The same from an OpenCV image as cv::imread gives it: CV_8UC1, CV_8UC3 (BGR) or CV_8UC4 (BGRA).
  int addTexture(const std::string& name, const cv::Mat& image);

  // Returns the material's index for the meshes. A material without a texture keeps the default
  // wrap modes (they are not stored in the file).
  int addMaterial(const Material& material);
  // Shorthand: a material with a colour, a texture (-1: none) and an emission.
  int addMaterial(const std::string& name, const Eigen::Vector3f& base_colour, int texture = -1,
                  const Eigen::Vector3f& emissive = Eigen::Vector3f::Zero());

  // A triangle mesh, its vertices mapped by `transform` (normals by its inverse transpose, the
  // winding flipped for a mirroring transform). `normals` and `uvs` are empty or one per
  // position; texture coordinates follow glTF: (0, 0) is the top-left corner of the image.
  // material -1 is glTF's default material (white). Returns the mesh index in scene().meshes.
  int addMesh(const std::string& name, SemanticClass semantic_class,
              std::vector<Eigen::Vector3f> positions, std::vector<Eigen::Vector3f> normals,
              std::vector<Eigen::Vector2f> uvs, std::vector<uint32_t> indices, int material,
              const Eigen::Affine3f& transform = Eigen::Affine3f::Identity());

  // An axis-aligned box of `size` (x, y, z extents) centred at `centre`, turned by `yaw` (radians,
  // about +z): 24 vertices with face normals, 12 triangles facing out. Each face is mapped to
  // texture coordinates in metres / uv_metres (so a texture repeats every uv_metres).
  int addBox(const std::string& name, const Eigen::Vector3f& centre, const Eigen::Vector3f& size,
             float yaw, SemanticClass semantic_class, int material, float uv_metres = 1.0f);
  // A planar quad p0 p1 p2 p3 (counter-clockwise seen from the side it faces), two triangles,
  // with the face normal and uvs: p0 -> (0, 0), p1 -> (u, 0), p2 -> (u, v), p3 -> (0, v) where
  // u = |p1 - p0| / uv_metres and v = |p3 - p0| / uv_metres.
  int addQuad(const std::string& name, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
              const Eigen::Vector3f& p2, const Eigen::Vector3f& p3, SemanticClass semantic_class,
              int material, float uv_metres = 1.0f);
  // A horizontal rectangle [lo, hi] in x, y at height z, facing up; uvs are world x, y divided by
  // uv_metres (v along -y so the image is not mirrored seen from above with x right, y up).
  int addGroundQuad(const std::string& name, const Eigen::Vector2f& lo, const Eigen::Vector2f& hi,
                    float z, SemanticClass semantic_class, int material, float uv_metres = 1.0f);

  // A directional light: irradiance (linear RGB, W/m^2) on a surface facing `direction_to_light`.
  void addSun(const Eigen::Vector3f& direction_to_light, const Eigen::Vector3f& irradiance);
  // A point light: intensity (linear RGB, W/sr) at `position`, up to `range` metres (0: no limit).
  void addLamp(const Eigen::Vector3f& position, const Eigen::Vector3f& intensity, float range = 0);
  void setSky(const Eigen::Vector3f& zenith, const Eigen::Vector3f& horizon,
              const Eigen::Vector3f& ambient);
  // The class of meshes without one in a file; written to the file's scene extras. Meshes built
  // here always have their own class, so this only matters for files edited by hand later.
  void setDefaultClass(SemanticClass semantic_class);

  // The scene as loadGltfScene() will return it from the file write() makes: textures no
  // material uses are left out, values pass through the file's number formats.
  Scene scene() const;
  // `.glb`: one binary file with the buffer and PNG images inside. `.gltf`: JSON with
  // `<stem>.bin` and `<stem>_<texture index>.png` beside it. Throws InputError when the file
  // cannot be written, or for another extension.
  void write(const std::string& path) const;

  size_t meshCount() const { return scene_.meshes.size(); }
  size_t triangleCount() const { return scene_.triangleCount(); }

 private:
  Scene scene_;
  std::optional<SemanticClass> default_class_;
  // What the file stores for lights (so that scene() matches the loader exactly).
  struct SunRecord {
    Eigen::Quaterniond rotation;
    std::array<double, 3> colour;
    double intensity;
  };
  struct LampRecord {
    std::array<double, 3> colour;
    double intensity;
  };
  std::vector<SunRecord> sun_records_;
  std::vector<LampRecord> lamp_records_;
  std::vector<std::string> mesh_names_;  // node and mesh name in the file, per mesh
};

}  // namespace vilivo::sim
