#include "sim/render/ground_cover.h"

#include <gtest/gtest.h>

#include "sim/scene/test_scenes.h"

namespace vilivo::sim {
namespace {

using test_scenes::addBox;
using test_scenes::addGround;

// A ground plane, a body 0.3 m off it over x 4-6.5, y -1..1, a wall and a low canopy out of reach.
Scene scene() {
  Scene s;
  s.materials.push_back(Material{});
  addGround(&s, -30, -30, 30, 30, 0.0f, 4, 1.0f, SemanticClass::kDrivableGround, 0, "ground");
  addBox(&s, {4.0f, -1.0f, 0.3f}, {6.5f, 1.0f, 1.4f}, SemanticClass::kVehicle, 0, "body");
  addBox(&s, {-5.0f, 5.0f, 0.0f}, {5.0f, 5.2f, 3.0f}, SemanticClass::kWall, 0, "wall");
  addBox(&s, {-8.0f, -8.0f, 2.5f}, {-6.0f, -6.0f, 2.7f}, SemanticClass::kVegetation, 0, "canopy");
  return s;
}

TEST(GroundCover, TheLowestStandingSurfaceWithinTheClearance) {
  const Scene s = scene();
  const GroundCover cover(s, 2.0f);
  EXPECT_EQ(cover.above({5.0f, 0.0f, 0.0f}), SemanticClass::kVehicle);
  EXPECT_EQ(cover.above({4.01f, 0.99f, 0.0f}), SemanticClass::kVehicle);   // just inside the outline
  EXPECT_EQ(cover.above({3.98f, 0.0f, 0.0f}), std::nullopt);              // just outside
  EXPECT_EQ(cover.above({5.0f, 0.0f, 0.5f}), SemanticClass::kVehicle);    // the top, 0.9 m above
  EXPECT_EQ(cover.above({5.0f, 0.0f, 1.39f}), std::nullopt);              // within kLift of the top
  EXPECT_EQ(cover.above({-7.0f, -7.0f, 0.0f}), std::nullopt);             // the canopy above 2 m
  EXPECT_EQ(cover.above({-7.0f, -7.0f, 1.0f}), SemanticClass::kVegetation);
  EXPECT_EQ(cover.above({0.0f, 0.0f, 0.0f}), std::nullopt);
  EXPECT_EQ(cover.above({100.0f, 0.0f, 0.0f}), std::nullopt);             // off the grid
}

// mayCover() is a superset of above() (a ray tracer may skip only where it is false), and false
// over open ground.
TEST(GroundCover, MayCoverWhereverAboveFindsSomething) {
  const Scene s = scene();
  const GroundCover cover(s, 2.0f);
  int covered = 0, skipped = 0;
  for (float y = -10.0f; y <= 10.0f; y += 0.05f)
    for (float x = -10.0f; x <= 10.0f; x += 0.05f) {
      const bool may = cover.mayCover(x, y);
      if (cover.above({x, y, 0.0f})) {
        ++covered;
        EXPECT_TRUE(may) << x << ", " << y;
      }
      skipped += !may;
    }
  EXPECT_GT(covered, 1500);
  EXPECT_GT(skipped, 100000);  // most of the 160,000 points
  EXPECT_FALSE(cover.mayCover(0.0f, 0.0f));
  EXPECT_TRUE(cover.mayCover(0.0f, 5.1f));  // on the wall's plan (edge-on faces count here)
}

// A moving mesh is tested by its plan box as update() last read it.
TEST(GroundCover, MovingMeshesFollowUpdate) {
  Scene s = scene();
  const size_t body = 1;
  ASSERT_EQ(s.meshes[body].name, "body");
  GroundCover cover(s, 2.0f, {body});
  EXPECT_TRUE(cover.mayCover(5.0f, 0.0f));
  EXPECT_FALSE(cover.mayCover(15.0f, 0.0f));
  for (Eigen::Vector3f& p : s.meshes[body].positions) p.x() += 10.0f;
  EXPECT_FALSE(cover.mayCover(15.0f, 0.0f));  // not yet read
  cover.update();
  EXPECT_TRUE(cover.mayCover(15.0f, 0.0f));
  EXPECT_FALSE(cover.mayCover(5.0f, 0.0f));
}

}  // namespace
}  // namespace vilivo::sim
