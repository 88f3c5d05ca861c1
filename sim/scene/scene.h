// A scene as the renderer sees it: triangle meshes in world coordinates with materials, textures
// and semantic classes, and the lights. Loaded from glTF (gltf_loader.h) or built in code
// (scene_builder.h); the renderer never sees glTF.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene/semantic_class.h"

namespace vilivo::sim {

enum class WrapMode : uint8_t { kRepeat, kClampToEdge, kMirroredRepeat };

// An 8-bit sRGB(A) image as stored in the file; the renderer builds its filtered copy from it.
struct TextureImage {
  std::string name;  // for errors and logs: the glTF image name or URI
  int width = 0;
  int height = 0;
  int channels = 0;            // 3 or 4
  std::vector<uint8_t> pixels;  // row-major, top row first
};

struct Material {
  std::string name;
  Eigen::Vector3f base_colour = Eigen::Vector3f::Ones();  // linear RGB factor
  int base_colour_texture = -1;                            // index into Scene::textures
  WrapMode wrap_s = WrapMode::kRepeat;
  WrapMode wrap_t = WrapMode::kRepeat;
  Eigen::Vector3f emissive = Eigen::Vector3f::Zero();  // linear RGB radiance, W / (sr m^2)
  // glTF's pbrMetallicRoughness.roughnessFactor. Below kSmoothRoughness the surface is a smooth
  // dielectric (glass, index 1.5) that mirrors the sky by Fresnel's law over its diffuse colour;
  // otherwise it is Lambertian (docs/renderer.md#materials).
  float roughness = 1.0f;
};

inline constexpr float kSmoothRoughness = 0.1f;

// One triangle mesh in world coordinates (node transforms applied).
struct Mesh {
  std::string name;  // "node/mesh/primitive" path, for errors
  SemanticClass semantic_class = SemanticClass::kOtherObstacle;
  int material = -1;  // index into Scene::materials; -1 is the glTF default material
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // per vertex, unit; empty for flat shading
  std::vector<Eigen::Vector2f> uvs;      // per vertex; empty without texture coordinates
  std::vector<uint32_t> indices;         // three per triangle
};

// A directional light (the sun): irradiance on a surface facing it, linear RGB, W / m^2.
struct DirectionalLight {
  Eigen::Vector3f direction_to_light = Eigen::Vector3f(0, 0, 1);  // unit, world
  Eigen::Vector3f irradiance = Eigen::Vector3f::Zero();
};

// A point light (a ceiling lamp): intensity in W / sr, falling off with the squared distance,
// within `range` metres (0: unlimited).
struct PointLight {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f intensity = Eigen::Vector3f::Zero();
  float range = 0.0f;
};

struct Scene {
  std::string name;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<TextureImage> textures;
  std::vector<DirectionalLight> suns;
  std::vector<PointLight> lamps;
  // Radiance of the sky seen at the zenith and at the horizon (linear RGB); the ambient light that
  // a surface facing up receives from the sky is pi times the zenith radiance. Indoors both are
  // small and `ambient` stands for light bounced off walls and floor.
  Eigen::Vector3f sky_zenith = Eigen::Vector3f::Zero();
  Eigen::Vector3f sky_horizon = Eigen::Vector3f::Zero();
  Eigen::Vector3f ambient = Eigen::Vector3f::Zero();  // irradiance from every direction, W / m^2

  size_t triangleCount() const;
  // The world-space bounds of all meshes.
  void bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const;
};

}  // namespace vilivo::sim
