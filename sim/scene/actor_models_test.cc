#include "sim/scene/actor_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "sim/scene/scene_generator.h"

namespace vilivo::sim {
namespace {

using Eigen::Vector3f;

// The first triangle of `scene` along o + t d (Moeller-Trumbore, both faces): its distance and
// the material of its mesh, or t = inf.
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  std::string material;
};

Hit firstHit(const Scene& scene, const Vector3f& o, const Vector3f& d) {
  Hit best;
  for (const Mesh& m : scene.meshes)
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const Vector3f &a = m.positions[m.indices[i]], &b = m.positions[m.indices[i + 1]], &c = m.positions[m.indices[i + 2]];
      const Vector3f e1 = b - a, e2 = c - a, p = d.cross(e2);
      const float det = e1.dot(p);
      if (std::abs(det) < 1e-12f) continue;
      const Vector3f s = o - a;
      const float u = s.dot(p) / det;
      const Vector3f q = s.cross(e1);
      const float v = d.dot(q) / det, t = e2.dot(q) / det;
      if (u < 0 || v < 0 || u + v > 1 || t <= 0 || t >= best.t) continue;
      best.t = t;
      best.material = scene.materials[static_cast<size_t>(m.material)].name;
    }
  return best;
}

TEST(CarShape, EveryBodyTypeWithItsOwnProportions) {
  std::set<CarBody> seen;
  double suv_height = 0, saloon_height = 0, hatch_length = 0, saloon_length = 0;
  int suvs = 0, saloons = 0, hatches = 0;
  for (int i = 0; i < 200; ++i) {
    const CarShape s = randomCarShape(9, i);
    seen.insert(s.body);
    EXPECT_GE(s.length, 3.8f);
    EXPECT_LE(s.length, 4.9f);
    EXPECT_GE(s.width, 1.7f);
    EXPECT_LE(s.width, 1.92f);
    EXPECT_GE(s.height, 1.4f);
    EXPECT_LE(s.height, 1.95f);
    EXPECT_GT(s.ground_clearance, 0.12f);
    EXPECT_LT(s.ground_clearance, s.wheel_radius);  // the sill is below the axle
    EXPECT_GT(s.wheelbase, 0.55f * s.length);
    if (s.body == CarBody::kSuv) suv_height += s.height, ++suvs;
    if (s.body == CarBody::kSaloon) saloon_height += s.height, saloon_length += s.length, ++saloons;
    if (s.body == CarBody::kHatchback) hatch_length += s.length, ++hatches;
  }
  EXPECT_EQ(seen.size(), 4u);
  ASSERT_GT(suvs * saloons * hatches, 0);
  EXPECT_GT(suv_height / suvs, saloon_height / saloons + 0.1);
  EXPECT_LT(hatch_length / hatches, saloon_length / saloons - 0.3);
  // The same seed and index, the same car.
  EXPECT_EQ(randomCarShape(9, 17).length, randomCarShape(9, 17).length);
  EXPECT_NE(randomCarShape(9, 17).length, randomCarShape(10, 17).length);
}

// What a free-space contour meets at the side of a car: the wheels standing in their arches, the
// sill between them, the gap under the body, rounded corners; and glass that is smooth.
TEST(ProceduralCar, WheelsInArchesAGapUnderTheBodyAndRoundedCorners) {
  for (const CarBody body : {CarBody::kHatchback, CarBody::kSaloon, CarBody::kSuv, CarBody::kVan}) {
    CarShape s;
    s.body = body;
    s.length = body == CarBody::kHatchback ? 4.0f : 4.6f;
    s.width = 1.8f;
    s.height = body == CarBody::kVan ? 1.85f : body == CarBody::kSuv ? 1.7f : 1.45f;
    s.wheelbase = 0.6f * s.length;
    s.rear_overhang = 0.2f * s.length;
    s.ground_clearance = 0.16f;
    s.wheel_radius = 0.32f;
    const Scene car = proceduralCar(s, "car");
    SCOPED_TRACE(carBodyName(body));
    const float R = s.wheel_radius, side = 0.5f * s.width;
    const Vector3f left(0, -1, 0);  // rays from the car's left (+y) towards its centre line
    for (const float axle : {0.0f, s.wheelbase}) {
      // At the axle, at the wheel's centre height: the tyre, 2 cm inside the body's side.
      const Hit wheel = firstHit(car, {axle, 5.0f, R}, left);
      EXPECT_EQ(wheel.material, "tyre");
      EXPECT_NEAR(5.0f - wheel.t, side - 0.02f, 1e-3f);
      // Over the tyre's top, under the arch's roof: the arch is open there, and the ray meets the
      // car's floor between the arches 0.3 m in.
      const Hit arch = firstHit(car, {axle, 5.0f, 2.0f * R + 0.03f}, left);
      EXPECT_NEAR(5.0f - arch.t, side - 0.3f, 1e-3f);
      // The arch's roof: a ray straight up just outside the tyre's face meets it above the wheel.
      const Hit roof = firstHit(car, {axle + 0.5f * R, side - 0.01f, 0.0f}, {0, 0, 1});
      EXPECT_EQ(roof.material, "paint");
      EXPECT_GT(roof.t, R + 0.8f * R);
    }
    // Between the axles: the sill's side at the body's full width above the clearance, nothing
    // under it (a ray below the sill crosses the whole car).
    const float mid = 0.5f * s.wheelbase;
    const Hit sill = firstHit(car, {mid, 5.0f, s.ground_clearance + 0.05f}, left);
    EXPECT_EQ(sill.material, "paint");
    EXPECT_NEAR(5.0f - sill.t, side, 1e-3f);
    EXPECT_EQ(firstHit(car, {mid, 5.0f, 0.5f * s.ground_clearance}, left).t, std::numeric_limits<float>::infinity());
    // A rounded corner: towards the corner of the body's bounding box along the diagonal, the
    // body is met well inside the box (by r (sqrt 2 - 1) for a corner radius r >= 0.25 m).
    const float x1 = s.length - s.rear_overhang, z = s.ground_clearance + 0.35f;  // above the bumper
    const Vector3f corner(x1, side, z), diagonal = Vector3f(-1, -1, 0).normalized();
    const Hit c = firstHit(car, corner - 2.0f * diagonal, diagonal);
    EXPECT_GT(c.t - 2.0f, 0.25f * (std::sqrt(2.0f) - 1.0f) - 0.02f);
    // The greenhouse is smooth glass, the rest rough.
    for (const Material& m : car.materials) EXPECT_EQ(m.roughness < kSmoothRoughness, m.name == "glass") << m.name;
    const Hit window = firstHit(car, {mid, 5.0f, s.height - 0.15f}, left);
    EXPECT_EQ(window.material, "glass");
  }
}

// The generator parks the procedural cars: the lot's cars have wheels, glass and paint meshes of
// class vehicle, and their footprints stay inside their bays' 2.5 m.
TEST(SceneGenerator, ParkedCarsAreTheProceduralCar) {
  GeneratorOptions o;
  o.texture_size = 64;
  const Scene lot = generateScene(GeneratedSceneKind::kOutdoor, 1, o).scene();
  int wheels = 0, glass = 0;
  for (const Mesh& m : lot.meshes) {
    const std::string& mat = lot.materials[static_cast<size_t>(m.material)].name;
    if (m.name.find("_car") == std::string::npos) continue;
    EXPECT_EQ(m.semantic_class, SemanticClass::kVehicle) << m.name;
    wheels += mat == "car_tyre";
    if (mat == "car_glass") {
      ++glass;
      EXPECT_LT(lot.materials[static_cast<size_t>(m.material)].roughness, kSmoothRoughness);
    }
    if (m.name.find("_body") == std::string::npos) continue;
    Eigen::Vector2f lo = m.positions[0].head<2>(), hi = lo;
    for (const Vector3f& p : m.positions) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
    EXPECT_LT(hi.x() - lo.x(), 2.3f) << m.name;  // the rows' cars stand across x, in 2.5 m bays
  }
  EXPECT_GT(wheels, 40);
  EXPECT_EQ(glass, wheels);
}

}  // namespace
}  // namespace vilivo::sim
