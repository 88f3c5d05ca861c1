// A camera's view of the vehicle's own body, from the vehicle's dimensions: the pixels whose rays
// meet the ground within the footprint widened by a margin (the bumpers, doors and sills above
// it), or meet the vehicle's box (the footprint up to a body height) on the way down. A camera
// inside the box (a rear camera under the tailgate's lip) takes the footprint test only. The
// result is the largest such region's outline, simplified to a polygon for the rig file
// (RigCamera::body_mask_px), to be checked on an image with `vilivo calib mask --pictures` and
// edited by hand where the car is not a box.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vilivo/core/rig.h"

namespace vilivo {

struct BodyMaskOptions {
  double margin_m = 0.3;       // the footprint widened by this on every side
  double body_height_m = 1.5;  // the box's height
  double step_px = 4.0;        // the image grid the region is found on
  double tolerance_px = 3.0;   // the outline's simplification (cv::approxPolyDP)
};

// The polygon (image pixels), empty when the camera sees none of the body.
std::vector<Eigen::Vector2d> bodyMaskFromVehicle(const RigCamera& camera, const VehicleParams& vehicle,
                                                 const BodyMaskOptions& options = {});

}  // namespace vilivo
