// The YAML pieces of a rig file that other calibration files share (docs/rig-format.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "vilivo/core/rig.h"

namespace vilivo {

// A `vehicle` block: wheelbase, track, length, width, rear_overhang, max_steering_angle_deg, all
// required and checked as in a rig file. Throws InputError naming `where`, the line and the field.
VehicleParams parseVehicle(const YAML::Node& node, const std::string& where);

// The `undistorted: {fx, fy, cx, cy}` and `H_ground_from_undistorted` (3 rows of 3) fields of a map,
// both required, H invertible; `prefix` is the map's field path ("cameras[front]."). Throws
// InputError naming `where`, the line and the field.
GroundHomography parseGroundHomographyFields(const YAML::Node& map, const std::string& where,
                                             const std::string& prefix);

}  // namespace vilivo
