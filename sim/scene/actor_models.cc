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

// Triangles of one material, gathered from several solids into one mesh.
struct Part {
  std::vector<Vector3f> positions;
  std::vector<uint32_t> indices;
  void addTo(SceneBuilder* b, const std::string& name, SemanticClass cls, int material) const {
    b->addMesh(name, cls, positions, {}, {}, indices, material);
  }
};

// A convex solid lofted through `loops` (each with the same number of vertices, in order around
// it), capped at both ends; every triangle faces away from the solid's centroid. Flat shaded.
void addSolid(Part* part, const std::vector<Loop>& loops) {
  const uint32_t base = static_cast<uint32_t>(part->positions.size());
  std::vector<Vector3f>& P = part->positions;
  for (const Loop& l : loops) P.insert(P.end(), l.begin(), l.end());
  Vector3f centroid = Vector3f::Zero();
  for (size_t i = base; i < P.size(); ++i) centroid += P[i];
  centroid /= static_cast<float>(P.size() - base);
  const uint32_t n = static_cast<uint32_t>(loops.front().size());
  std::vector<uint32_t>& idx = part->indices;
  const auto tri = [&](uint32_t a, uint32_t c, uint32_t d) {
    a += base, c += base, d += base;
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
}

void addSolid(SceneBuilder* b, const std::string& name, SemanticClass cls, int material, const std::vector<Loop>& loops) {
  Part part;
  addSolid(&part, loops);
  part.addTo(b, name, cls, material);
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

CarShape carShapeFromUniforms(const double u[7]) {
  // Per body type: length, width, height, sill clearance and wheel radius ranges (m), wheelbase
  // and rear overhang as shares of the length.
  struct Range {
    float l0, l1, w0, w1, h0, h1, g0, g1, r0, r1, wheelbase, rear;
  };
  static const Range kRanges[4] = {
      {3.8f, 4.3f, 1.70f, 1.80f, 1.42f, 1.55f, 0.14f, 0.17f, 0.30f, 0.32f, 0.62f, 0.18f},  // hatchback
      {4.4f, 4.9f, 1.76f, 1.86f, 1.40f, 1.50f, 0.13f, 0.16f, 0.31f, 0.33f, 0.60f, 0.22f},  // saloon
      {4.3f, 4.8f, 1.82f, 1.92f, 1.62f, 1.75f, 0.19f, 0.23f, 0.35f, 0.38f, 0.60f, 0.20f},  // SUV
      {4.5f, 4.9f, 1.82f, 1.92f, 1.75f, 1.95f, 0.15f, 0.18f, 0.31f, 0.33f, 0.62f, 0.19f},  // van
  };
  const auto lerp = [](float a, float b, double t) { return a + (b - a) * static_cast<float>(t); };
  CarShape s;
  s.body = static_cast<CarBody>(std::min(3, static_cast<int>(u[0] * 4)));
  const Range& g = kRanges[static_cast<int>(s.body)];
  s.length = lerp(g.l0, g.l1, u[1]);
  s.width = lerp(g.w0, g.w1, u[2]);
  s.height = lerp(g.h0, g.h1, u[3]);
  s.ground_clearance = lerp(g.g0, g.g1, u[4]);
  s.wheel_radius = lerp(g.r0, g.r1, u[5]);
  s.wheelbase = g.wheelbase * s.length;
  s.rear_overhang = g.rear * s.length;
  s.paint = std::min(7, static_cast<int>(u[6] * 8));
  return s;
}

CarShape randomCarShape(uint64_t seed, int index) {
  CounterRng r(seed, RandomStream::kSceneGeneration, static_cast<uint64_t>(index), 0xCA);
  double u[7];
  for (double& x : u) x = r.uniform();
  return carShapeFromUniforms(u);
}

const char* carBodyName(CarBody body) {
  switch (body) {
    case CarBody::kHatchback: return "hatchback";
    case CarBody::kSaloon: return "saloon";
    case CarBody::kSuv: return "suv";
    case CarBody::kVan: return "van";
  }
  return "?";
}

Scene proceduralCar(const CarShape& s, const std::string& name) {
  SceneBuilder b(name);
  const int paint = b.addMaterial("paint", paletteColour(s.paint));
  Material glass_material;
  glass_material.name = "glass";
  glass_material.base_colour = {0.03f, 0.035f, 0.04f};
  glass_material.roughness = 0.0f;  // smooth: it mirrors the sky
  const int glass = b.addMaterial(glass_material);
  const int tyre = b.addMaterial("tyre", {0.02f, 0.02f, 0.02f});
  const int trim = b.addMaterial("bumper", {0.06f, 0.06f, 0.065f});
  const SemanticClass cls = SemanticClass::kVehicle;
  const float x0 = -s.rear_overhang, x1 = s.length - s.rear_overhang, W = s.width, g = s.ground_clearance;
  const float R = s.wheel_radius, arch = R + 0.06f;  // the arch's radius, about the wheel's centre
  const float sill_top = R + arch + 0.05f;           // the lower body's top: a strip above the arches
  const float r = 0.25f + 0.2f * std::clamp((W - 1.7f) / 0.22f, 0.0f, 1.0f);
  const float belt = std::min(sill_top + (s.body == CarBody::kSuv ? 0.22f : 0.14f), s.height - 0.42f);
  // The lower body, cut along x at the arches: the overhangs (rounded in plan), the sill between
  // the axles, and over each wheel a floor between the arches and the arches' roofs at the sides,
  // which follow the arch's circle in four slabs.
  const auto clipped = [&](float xa, float xb, float z) {
    // The plan rounded rectangle's part in [xa, xb] (it is convex): its vertices clamped to the
    // cut, and of each run of vertices on a cut only the run's two ends kept.
    const Loop full = roundedRect(x0, x1, W, z, r);
    Loop out;
    const size_t n = full.size();
    const auto cut = [&](const Vector3f& p) { return p.x() <= xa ? -1 : p.x() >= xb ? 1 : 0; };
    for (size_t i = 0; i < n; ++i) {
      const Vector3f& p = full[i];
      const int c = cut(p);
      if (c != 0 && cut(full[(i + n - 1) % n]) == c && cut(full[(i + 1) % n]) == c) continue;  // inside a run
      out.emplace_back(std::clamp(p.x(), xa, xb), p.y(), z);
    }
    return out;
  };
  Part body, glasshouse, bumpers, wheels;
  addSolid(&body, {clipped(x0, -arch, g), clipped(x0, -arch, sill_top)});
  addSolid(&body, {clipped(s.wheelbase + arch, x1, g), clipped(s.wheelbase + arch, x1, sill_top)});
  // A slab [xa, xb] x [ya, yb] from its bottom (za at xa, zb at xb) to z_top.
  const auto slab = [&](float xa, float xb, float ya, float yb, float za, float zb, float z_top) {
    addSolid(&body, {{{xa, ya, za}, {xa, yb, za}, {xa, yb, z_top}, {xa, ya, z_top}},
                     {{xb, ya, zb}, {xb, yb, zb}, {xb, yb, z_top}, {xb, ya, z_top}}});
  };
  slab(arch, s.wheelbase - arch, -0.5f * W, 0.5f * W, g, g, sill_top);
  const float inner = 0.5f * W - 0.3f;  // the arches are 0.3 m deep, the wheels 0.22 m wide
  for (int axle = 0; axle < 2; ++axle) {
    const float ax = axle ? s.wheelbase : 0.0f;
    slab(ax - arch, ax + arch, -inner, inner, g, g, sill_top);  // the floor between the arches
    constexpr int kSlabs = 4;
    const auto roof = [&](float x) { return R + std::sqrt(std::max(arch * arch - (x - ax) * (x - ax), 0.0f)); };
    for (int k = 0; k < kSlabs; ++k) {
      const float xa = ax - arch + 2 * arch * k / kSlabs, xb = ax - arch + 2 * arch * (k + 1) / kSlabs;
      for (int side = -1; side <= 1; side += 2)
        slab(xa, xb, side > 0 ? inner : -0.5f * W, side > 0 ? 0.5f * W : -inner, std::min(roof(xa), sill_top - 0.02f),
             std::min(roof(xb), sill_top - 0.02f), sill_top);
    }
  }
  // The upper body: from the sill's top to the beltline, a little narrower at the top.
  addSolid(&body, {roundedRect(x0, x1, W, sill_top, r), roundedRect(x0 + 0.03f, x1 - 0.05f, W - 0.04f, belt, r)});
  // The greenhouse: from the rear window's foot to the windscreen's, narrower at the roof, sloped
  // at both ends; where they stand and how far they slope is the body type's.
  struct Glasshouse {
    float rear_foot, front_foot, rear_slope, front_slope;  // shares of the length; metres
  };
  static const Glasshouse kGlass[4] = {
      {0.05f, 0.66f, 0.2f, 0.7f},   // hatchback: a steep tailgate
      {0.2f, 0.7f, 0.38f, 0.75f},   // saloon: a boot behind the rear window
      {0.04f, 0.68f, 0.12f, 0.6f},  // SUV: upright both ends
      {0.03f, 0.78f, 0.06f, 0.55f}, // van: a long roof
  };
  const Glasshouse& gh = kGlass[static_cast<int>(s.body)];
  const float gx0 = x0 + gh.rear_foot * s.length, gx1 = x0 + gh.front_foot * s.length;
  addSolid(&glasshouse, {roundedRect(gx0, gx1, W - 0.1f, belt, 0.2f),
            roundedRect(gx0 + gh.rear_slope, gx1 - gh.front_slope, W - 0.34f, s.height, 0.15f)});
  // Bumpers standing 4 cm proud of the body, front and rear.
  for (int end = 0; end < 2; ++end) {
    const float xa = end ? x1 - 0.12f : x0 - 0.04f, xb = end ? x1 + 0.04f : x0 + 0.12f;
    addSolid(&bumpers, {roundedRect(xa, xb, W - 0.2f, g + 0.06f, 0.08f, 2), roundedRect(xa, xb, W - 0.2f, g + 0.3f, 0.08f, 2)});
  }
  // Wheels: cylinders on the axles in their arches, their outer faces 2 cm inside the body's side.
  for (int k = 0; k < 4; ++k) {
    const float cx = k < 2 ? s.wheelbase : 0.0f, side = k % 2 ? 1.0f : -1.0f;
    const float y_out = side * (0.5f * W - 0.02f), y_in = side * (0.5f * W - 0.24f);
    Loop outer, inner_face;
    for (int i = 0; i < 14; ++i) {
      const float a = static_cast<float>(2 * M_PI) * i / 14;
      outer.emplace_back(cx + R * std::cos(a), y_out, R + R * std::sin(a));
      inner_face.emplace_back(cx + R * std::cos(a), y_in, R + R * std::sin(a));
    }
    addSolid(&wheels, {inner_face, outer});
  }
  body.addTo(&b, "body", cls, paint);
  glasshouse.addTo(&b, "greenhouse", cls, glass);
  bumpers.addTo(&b, "bumpers", cls, trim);
  wheels.addTo(&b, "wheels", cls, tyre);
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
