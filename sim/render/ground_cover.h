// What stands over the ground, in plan: the labels' footprint rule (ground a camera sees under an
// object is the object's; docs/renderer.md, "Labels") needs, for a point on the ground, the
// lowest surface straight above it below the free-space clearance.
//
// The triangles of the meshes that stand on the ground (standsOnGround(): all but the drivable
// classes, the ceiling and the sky) are binned by their bounding boxes on a plan grid of 0.5 m cells. Two uses:
//  - mayCover(): whether any triangle could be above a point, for the ray tracer to skip the
//    vertical ray where nothing is (conservative: a point that a ray would find covered always
//    answers true); the meshes that move between frames are kept out of the grid and tested by
//    their plan boxes as update() last took them;
//  - above(): the answer itself by geometry, for the OpenGL backend, which traces no rays.
// Triangles seen edge-on from above (the faces of walls) are left out of above(): a vertical ray
// only grazes them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/scene/scene.h"

namespace vilivo::sim {

class GroundCover final {
 public:
  static constexpr float kLift = 0.05f;  // the rule looks from this far above the ground point
  static constexpr float kCell = 0.5f;   // plan cell, metres

  // `moving`: mesh indices whose vertices change between frames. The scene must outlive this.
  GroundCover(const Scene& scene, float clearance, const std::vector<size_t>& moving = {});

  // Takes the moving meshes' plan boxes from the scene again.
  void update();

  // False only where no standing triangle's plan box contains (x, y).
  bool mayCover(float x, float y) const;
  // The class of the lowest standing surface above the ground point p (world), between kLift and
  // the clearance over it; static meshes only.
  std::optional<SemanticClass> above(const Eigen::Vector3f& p) const;

 private:
  struct Triangle {
    Eigen::Vector3f v[3];
    float area2 = 0.0f;  // twice the signed area in plan
    SemanticClass cls = SemanticClass::kInvalid;
  };
  int cellIndex(float x, float y) const;  // -1 outside the grid

  const Scene& scene_;
  float clearance_;
  std::vector<size_t> moving_;
  std::vector<Eigen::AlignedBox2f> moving_boxes_;
  std::vector<Triangle> tris_;
  Eigen::Vector2f lo_ = Eigen::Vector2f::Zero();
  int nx_ = 0, ny_ = 0;
  // Per cell, the triangles of tris_ whose plan box touches it (CSR), and whether any standing
  // triangle's box does (edge-on ones included).
  std::vector<uint32_t> first_, tri_index_;
  std::vector<uint8_t> touched_;
};

}  // namespace vilivo::sim
