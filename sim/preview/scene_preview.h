// A top-down orthographic picture of a scenario for authoring: the scene seen from above (ceiling
// and sky left out, each triangle in its material's colour, nearer the sky drawn last), the path
// (forward red, reversing blue), the vehicle's footprint at intervals, the start (green) and the
// end. Used in docs and the dashboard (`vilivo scene preview`).
#pragma once

#include <opencv2/core.hpp>

#include "sim/trajectory/ackermann_path.h"
#include "sim/trajectory/scenario.h"
#include "sim/scene/scene.h"

namespace vilivo::sim {

struct PreviewOptions {
  double metres_per_pixel = 0.05;
  double footprint_every_m = 4.0;  // footprints along the path
  double margin_m = 2.0;           // around the scene's ground
};

// BGR image, x east to the right, y north up. Throws InputError (naming the scenario file and
// `path`) when the path leaves the scene's drivable ground, or the scene has none.
cv::Mat renderScenePreview(const Scene& scene, const Scenario& scenario, const AckermannTrajectory& trajectory,
                           const PreviewOptions& options = {});

}  // namespace vilivo::sim
