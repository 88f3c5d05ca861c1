// The vehicle's footprint against the obstacles of a scene, in 2D.
//
// Every triangle of a mesh that a car cannot drive through (any class but drivable ground, lane
// marking, ceiling and sky) whose height range meets (min_height, max_height] is projected onto
// the ground; the footprint rectangle (VehicleParams, grown by a margin) is tested against these
// projections with the separating-axis theorem, through a uniform grid of 1 m cells.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/trajectory/ackermann_path.h"
#include "sim/scene/scene.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se2.h"

namespace vilivo::sim {

// The corners of the rectangle [lo, hi] of a body frame placed at T, counter-clockwise.
std::array<Eigen::Vector2d, 4> rectangleCorners(const SE2& T, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
// Whether two convex quadrilaterals overlap (separating-axis test).
bool quadsOverlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b);

class ObstacleMap final {
 public:
  explicit ObstacleMap(const Scene& scene, double min_height = 0.02, double max_height = 2.0);

  // The name of a mesh the footprint at T_W_B overlaps, or nothing.
  std::optional<std::string> collision(const SE2& T_W_B, const VehicleParams& vehicle,
                                       double margin = 0.0) const;
  // The distance from the footprint's boundary to the nearest obstacle triangle within `search`
  // metres (search when none is nearer).
  double clearance(const SE2& T_W_B, const VehicleParams& vehicle, double search = 3.0) const;
  size_t triangleCount() const { return tris_.size(); }

 private:
  struct Tri {
    Eigen::Vector2d p[3];
    int mesh;
  };
  std::vector<Tri> tris_;
  std::vector<std::string> names_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<int> candidates(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;
};

// Checks the trajectory every 5 cm of path: throws InputError naming `where`, the time, the
// manoeuvre and the object hit.
void checkTrajectoryCollisions(const AckermannTrajectory& trajectory, const ObstacleMap& obstacles,
                               const VehicleParams& vehicle, const std::string& where);

// The bounding box of the scene's drivable ground (the meshes whose class is free space).
struct GroundBounds {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
};
// Throws InputError naming the scene file when it has no drivable ground.
GroundBounds groundBounds(const Scene& scene, const std::string& scene_file);

// Checks every 5 cm of path that the vehicle's reference point stays over the ground's box (a
// start off the map would render a void): throws InputError naming `where`, field "path", the
// box and where the path leaves it.
void checkTrajectoryOnGround(const AckermannTrajectory& trajectory, const GroundBounds& ground,
                             const std::string& where);

}  // namespace vilivo::sim
