// Checks of a whole rig beyond what its file format guarantees: that it can feed a surround view.
#pragma once

#include <string>
#include <vector>

#include "vilivo/core/rig.h"

namespace vilivo {

struct RigCheckReport {
  // Share of the bird's-eye cells outside the footprint whose ground point at least one camera
  // (two cameras) sees inside its image.
  double coverage_one = 0.0;
  double coverage_two = 0.0;
  // Per camera, the share of those cells it sees.
  std::vector<double> coverage_per_camera;
  // What would stop the rig from making a surround view; empty when none.
  std::vector<std::string> problems;

  bool ok() const { return problems.empty(); }
};

// The surround view needs the four cameras front, rear, left and right, each mounted on the car
// (within 0.5 m of its footprint, below 3 m) and seeing some ground, and together at least
// `min_coverage` of the bird's-eye cells outside the footprint.
RigCheckReport checkRig(const Rig& rig, double min_coverage = 0.95);

}  // namespace vilivo
