// The YAML pieces of a rig file that other calibration files share (docs/rig-format.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "vilivo/core/rig.h"

namespace vilivo {

// A `vehicle` block: wheelbase, track, length, width, rear_overhang, max_steering_angle_deg, all
// required and checked as in a rig file. Throws InputError naming `where`, the line and the field.
VehicleParams parseVehicle(const YAML::Node& node, const std::string& where);

}  // namespace vilivo
