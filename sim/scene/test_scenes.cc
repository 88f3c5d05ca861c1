#include "sim/scene/test_scenes.h"

#include <algorithm>

#include "vilivo/core/counter_rng.h"

namespace vilivo::sim::test_scenes {

void addBox(Scene* scene, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, SemanticClass c,
            int material, const std::string& name) {
  Mesh m;
  m.name = name;
  m.semantic_class = c;
  m.material = material;
  // Four vertices per face so that each face has its own texture coordinates.
  const Eigen::Vector3f corner[8] = {
      {lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), lo.z()},
      {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()}, {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& f : faces) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int k = 0; k < 4; ++k) m.positions.push_back(corner[f[k]]);
    m.uvs.insert(m.uvs.end(), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  scene->meshes.push_back(std::move(m));
}

void addGround(Scene* scene, float x0, float y0, float x1, float y1, float z, int cells,
               float uv_period, SemanticClass c, int material, const std::string& name) {
  Mesh m;
  m.name = name;
  m.semantic_class = c;
  m.material = material;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const float x = x0 + (x1 - x0) * i / cells, y = y0 + (y1 - y0) * j / cells;
      m.positions.emplace_back(x, y, z);
      m.normals.emplace_back(0, 0, 1);
      m.uvs.emplace_back(x / uv_period, -y / uv_period);
    }
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const uint32_t a = j * (cells + 1) + i, b = a + 1, d = a + cells + 1, e = d + 1;
      m.indices.insert(m.indices.end(), {a, b, e, a, e, d});
    }
  scene->meshes.push_back(std::move(m));
}

TextureImage grainTexture(int size, uint32_t seed, uint8_t mean, uint8_t amplitude) {
  TextureImage t;
  t.name = "grain";
  t.width = t.height = size;
  t.channels = 3;
  t.pixels.resize(static_cast<size_t>(size) * size * 3);
  for (int i = 0; i < size * size; ++i) {
    CounterRng r(seed, RandomStream::kSceneGeneration, 0, 0, i);
    const double u = r.uniform() + r.uniform() - 1.0;  // triangular in [-1, 1]
    const int v = std::clamp(static_cast<int>(mean + amplitude * u), 0, 255);
    for (int c = 0; c < 3; ++c) t.pixels[3 * i + c] = static_cast<uint8_t>(v);
  }
  return t;
}

TextureImage checkerTexture(int size, int squares) {
  TextureImage t;
  t.name = "checker";
  t.width = t.height = size;
  t.channels = 3;
  t.pixels.resize(static_cast<size_t>(size) * size * 3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool white = ((x * squares / size) + (y * squares / size)) % 2 == 0;
      for (int c = 0; c < 3; ++c) t.pixels[3 * (y * size + x) + c] = white ? 255 : 0;
    }
  return t;
}

Scene parkingLot(int ground_cells) {
  Scene s;
  s.name = "test-parking-lot";
  s.textures.push_back(grainTexture(512, 7, 110, 60));
  Material asphalt;
  asphalt.name = "asphalt";
  asphalt.base_colour = Eigen::Vector3f(0.8f, 0.8f, 0.8f);
  asphalt.base_colour_texture = 0;
  s.materials.push_back(asphalt);
  Material car;
  car.name = "car";
  car.base_colour = Eigen::Vector3f(0.5f, 0.08f, 0.06f);
  s.materials.push_back(car);
  Material wall;
  wall.name = "wall";
  wall.base_colour = Eigen::Vector3f(0.6f, 0.58f, 0.55f);
  s.materials.push_back(wall);
  addGround(&s, -40, -40, 40, 40, 0.0f, ground_cells, 2.0f, SemanticClass::kDrivableGround, 0,
            "ground");
  int k = 0;
  for (float x = -20; x <= 20; x += 2.8f)
    for (float y : {-6.0f, 6.0f}) {
      if (++k % 4 == 0) continue;  // an empty bay now and then
      addBox(&s, {x - 0.9f, y - 2.3f, 0.0f}, {x + 0.9f, y + 2.3f, 1.5f}, SemanticClass::kVehicle, 1,
             "car" + std::to_string(k));
    }
  addBox(&s, {-30, 12, 0}, {30, 12.3f, 3.0f}, SemanticClass::kWall, 2, "wall");
  DirectionalLight sun;
  sun.direction_to_light = Eigen::Vector3f(0.4f, 0.3f, 0.85f).normalized();
  sun.irradiance = Eigen::Vector3f(3.0f, 2.9f, 2.7f);
  s.suns.push_back(sun);
  s.sky_zenith = Eigen::Vector3f(0.25f, 0.35f, 0.6f);
  s.sky_horizon = Eigen::Vector3f(0.6f, 0.65f, 0.75f);
  return s;
}

}  // namespace vilivo::sim::test_scenes
