#include "sim/scene/actor_models.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/scene/scene_builder.h"
#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {

namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;
using Loop = std::vector<Vector3f>;

// A convex solid lofted through `loops` (each with the same number of vertices, in order around
// it), capped at both ends; every triangle faces away from the solid's centroid. Flat shaded.
void addSolid(SceneBuilder* b, const std::string& name, SemanticClass cls, int material, const std::vector<Loop>& loops) {
  std::vector<Vector3f> P;
  for (const Loop& l : loops) P.insert(P.end(), l.begin(), l.end());
  Vector3f centroid = Vector3f::Zero();
  for (const Vector3f& p : P) centroid += p;
  centroid /= static_cast<float>(P.size());
  const uint32_t n = static_cast<uint32_t>(loops.front().size());
  std::vector<uint32_t> idx;
  const auto tri = [&](uint32_t a, uint32_t c, uint32_t d) {
    const Vector3f normal = (P[c] - P[a]).cross(P[d] - P[a]);
    if (normal.squaredNorm() < 1e-14f) return;  // a degenerate sliver of a pinched loop
    const Vector3f mid = (P[a] + P[c] + P[d]) / 3.0f;
    if (normal.dot(mid - centroid) < 0.0f) std::swap(c, d);
    idx.insert(idx.end(), {a, c, d});
  };
  for (uint32_t l = 0; l + 1 < loops.size(); ++l)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = l * n + i, c = l * n + (i + 1) % n, d = (l + 1) * n + (i + 1) % n, e = (l + 1) * n + i;
      tri(a, c, d);
      tri(a, d, e);
    }
  const uint32_t last = static_cast<uint32_t>(loops.size() - 1) * n;
  for (uint32_t i = 1; i + 1 < n; ++i) {
    tri(0, i, i + 1);
    tri(last, last + i, last + i + 1);
  }
  b->addMesh(name, cls, P, {}, {}, idx, material);
}

// A rectangle [x0, x1] x [-w/2, w/2] at height z with corners rounded by r, `k` segments a corner.
Loop roundedRect(float x0, float x1, float w, float z, float r, int k = 4) {
  r = std::min({r, 0.5f * (x1 - x0), 0.5f * w});
  const Vector2f centres[4] = {{x1 - r, 0.5f * w - r}, {x0 + r, 0.5f * w - r}, {x0 + r, -0.5f * w + r}, {x1 - r, -0.5f * w + r}};
  Loop out;
  for (int c = 0; c < 4; ++c)
    for (int j = 0; j <= k; ++j) {
      const float a = static_cast<float>(M_PI / 2) * (c + static_cast<float>(j) / k);
      out.emplace_back(centres[c].x() + r * std::cos(a), centres[c].y() + r * std::sin(a), z);
    }
  return out;
}

// A horizontal ellipse of radii (rx, ry) about (x, y) at height z, n vertices.
Loop ellipse(float x, float y, float rx, float ry, float z, int n = 10) {
  Loop out;
  for (int i = 0; i < n; ++i) {
    const float a = static_cast<float>(2 * M_PI) * i / n;
    out.emplace_back(x + rx * std::cos(a), y + ry * std::sin(a), z);
  }
  return out;
}

Vector3f paletteColour(int i) {
  static const Vector3f palette[] = {{0.8f, 0.8f, 0.8f}, {0.05f, 0.05f, 0.06f}, {0.5f, 0.05f, 0.05f},
                                     {0.1f, 0.15f, 0.45f}, {0.45f, 0.47f, 0.5f}, {0.9f, 0.9f, 0.85f},
                                     {0.1f, 0.3f, 0.15f}, {0.6f, 0.45f, 0.2f}};
  return palette[((i % 8) + 8) % 8];
}

}  // namespace

CarShape randomCarShape(uint64_t seed, int index) {
  CounterRng r(seed, RandomStream::kSceneGeneration, static_cast<uint64_t>(index), 0xCA);
  CarShape s;
  s.length = static_cast<float>(4.0 + 0.9 * r.uniform());
  s.width = static_cast<float>(1.72 + 0.18 * r.uniform());
  s.height = static_cast<float>(1.4 + 0.25 * r.uniform());
  s.wheelbase = 0.6f * s.length;
  s.rear_overhang = 0.21f * s.length;
  s.ground_clearance = static_cast<float>(0.25 + 0.05 * r.uniform());
  s.wheel_radius = static_cast<float>(0.3 + 0.04 * r.uniform());
  s.paint = static_cast<int>(r.uniform() * 8);
  return s;
}

Scene proceduralCar(const CarShape& s, const std::string& name) {
  SceneBuilder b(name);
  const int paint = b.addMaterial("paint", paletteColour(s.paint));
  const int glass = b.addMaterial("glass", {0.03f, 0.035f, 0.04f});
  const int tyre = b.addMaterial("tyre", {0.02f, 0.02f, 0.02f});
  const int trim = b.addMaterial("bumper", {0.06f, 0.06f, 0.065f});
  const float x0 = -s.rear_overhang, x1 = s.length - s.rear_overhang, W = s.width, g = s.ground_clearance;
  const float belt = g + 0.5f + 0.25f * (s.height - 1.4f), r = 0.25f + 0.2f * (W - 1.72f) / 0.18f;
  // The body: tucked in at the sill, full width above it, a little narrower at the beltline.
  addSolid(&b, "body", SemanticClass::kVehicle, paint,
           {roundedRect(x0 + 0.06f, x1 - 0.06f, W - 0.08f, g, r), roundedRect(x0, x1, W, g + 0.14f, r),
            roundedRect(x0 + 0.03f, x1 - 0.05f, W - 0.04f, belt, r)});
  // The greenhouse: from the windscreen's foot behind the front axle to the rear window's,
  // narrower at the roof, sloped at both ends.
  const float gx0 = x0 + 0.18f * s.length, gx1 = x0 + 0.7f * s.length;
  addSolid(&b, "greenhouse", SemanticClass::kVehicle, glass,
           {roundedRect(gx0, gx1, W - 0.1f, belt, 0.2f), roundedRect(gx0 + 0.35f, gx1 - 0.75f, W - 0.34f, s.height, 0.15f)});
  // Bumpers standing 4 cm proud of the body, front and rear.
  for (int end = 0; end < 2; ++end) {
    const float xa = end ? x1 - 0.12f : x0 - 0.04f, xb = end ? x1 + 0.04f : x0 + 0.12f;
    addSolid(&b, end ? "bumper_front" : "bumper_rear", SemanticClass::kVehicle, trim,
             {roundedRect(xa, xb, W - 0.2f, g + 0.06f, 0.08f, 2), roundedRect(xa, xb, W - 0.2f, g + 0.26f, 0.08f, 2)});
  }
  // Wheels: cylinders on the axles, their outer faces flush with the body's side.
  for (int k = 0; k < 4; ++k) {
    const float cx = k < 2 ? s.wheelbase : 0.0f, side = k % 2 ? 1.0f : -1.0f;
    const float y_out = side * (0.5f * W - 0.02f), y_in = side * (0.5f * W - 0.24f);
    Loop outer, inner;
    for (int i = 0; i < 14; ++i) {
      const float a = static_cast<float>(2 * M_PI) * i / 14;
      outer.emplace_back(cx + s.wheel_radius * std::cos(a), y_out, s.wheel_radius + s.wheel_radius * std::sin(a));
      inner.emplace_back(cx + s.wheel_radius * std::cos(a), y_in, s.wheel_radius + s.wheel_radius * std::sin(a));
    }
    addSolid(&b, "wheel" + std::to_string(k), SemanticClass::kVehicle, tyre, {inner, outer});
  }
  return b.scene();
}

Scene proceduralPedestrian(uint64_t seed, int index, const std::string& name) {
  CounterRng r(seed, RandomStream::kSceneGeneration, static_cast<uint64_t>(index), 0x9E);
  const float h = static_cast<float>(1.6 + 0.3 * r.uniform());
  SceneBuilder b(name);
  const int shirt = b.addMaterial("shirt", paletteColour(static_cast<int>(8 * r.uniform())));
  const int trousers = b.addMaterial("trousers", 0.3f * paletteColour(static_cast<int>(8 * r.uniform())));
  const int skin = b.addMaterial("skin", {0.55f, 0.4f, 0.3f});
  const SemanticClass cls = SemanticClass::kPedestrian;
  for (int side = -1; side <= 1; side += 2) {
    const float y = 0.09f * side;
    addSolid(&b, side < 0 ? "leg_right" : "leg_left", cls, trousers,
             {ellipse(0, y, 0.075f, 0.07f, 0.0f, 8), ellipse(0, y, 0.08f, 0.075f, 0.47f * h, 8)});
    addSolid(&b, side < 0 ? "arm_right" : "arm_left", cls, shirt,
             {ellipse(0, 0.25f * side, 0.05f, 0.045f, 0.44f * h, 8), ellipse(0, 0.23f * side, 0.06f, 0.055f, 0.8f * h, 8)});
  }
  addSolid(&b, "torso", cls, shirt,
           {ellipse(0, 0, 0.12f, 0.18f, 0.46f * h), ellipse(0, 0, 0.12f, 0.2f, 0.62f * h), ellipse(0, 0, 0.11f, 0.21f, 0.82f * h)});
  addSolid(&b, "head", cls, skin,
           {ellipse(0, 0, 0.05f, 0.05f, 0.83f * h, 8), ellipse(0, 0, 0.1f, 0.085f, 0.9f * h, 8),
            ellipse(0, 0, 0.09f, 0.08f, 0.97f * h, 8), ellipse(0, 0, 0.03f, 0.03f, h, 8)});
  return b.scene();
}

void modelFootprint(const Scene& model, Eigen::Vector2f* lo, Eigen::Vector2f* hi) {
  *lo = Vector2f::Constant(std::numeric_limits<float>::max());
  *hi = Vector2f::Constant(std::numeric_limits<float>::lowest());
  for (const Mesh& m : model.meshes)
    for (const Vector3f& p : m.positions) {
      *lo = lo->cwiseMin(p.head<2>());
      *hi = hi->cwiseMax(p.head<2>());
    }
  if (lo->x() > hi->x()) *lo = *hi = Vector2f::Zero();
}

std::vector<size_t> appendActorModel(Scene* scene, const Scene& model, const std::string& prefix,
                                     std::optional<SemanticClass> semantic_class) {
  const int texture_base = static_cast<int>(scene->textures.size());
  const int material_base = static_cast<int>(scene->materials.size());
  scene->textures.insert(scene->textures.end(), model.textures.begin(), model.textures.end());
  for (Material m : model.materials) {
    if (m.base_colour_texture >= 0) m.base_colour_texture += texture_base;
    m.name = prefix + "/" + m.name;
    scene->materials.push_back(m);
  }
  std::vector<size_t> out;
  for (Mesh m : model.meshes) {
    m.name = prefix + "/" + m.name;
    if (m.material >= 0) m.material += material_base;
    if (semantic_class) m.semantic_class = *semantic_class;
    out.push_back(scene->meshes.size());
    scene->meshes.push_back(std::move(m));
  }
  return out;
}

}  // namespace vilivo::sim
