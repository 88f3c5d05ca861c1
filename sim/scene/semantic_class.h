// The semantic classes of the simulator's scenes and label images.
//
// Every mesh of a scene has one class (docs/scene-format.md says how a glTF file gives it). Label
// images hold the class id of the surface a pixel sees; docs/sim-outputs.md has the palette.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace vilivo::sim {

enum class SemanticClass : uint8_t {
  kInvalid = 0,        // outside the lens's field of view (label images only)
  kDrivableGround = 1,
  kLaneMarking = 2,
  kCurb = 3,
  kWall = 4,
  kPillar = 5,
  kVehicle = 6,
  kVegetation = 7,
  kOtherObstacle = 8,
  kCeiling = 9,
  kSky = 10,
  kPedestrian = 11,
};

inline constexpr int kNumSemanticClasses = 12;

// Free space is where a car may drive: the drivable classes.
inline bool isFreeSpace(SemanticClass c) {
  return c == SemanticClass::kDrivableGround || c == SemanticClass::kLaneMarking;
}

// What the free space is made of: everything on the ground, drivable or standing on it, not the
// ceiling above nor the sky (the surfaces that the exact free space's vertical rays meet).
inline bool isOnGround(SemanticClass c) { return c != SemanticClass::kCeiling && c != SemanticClass::kSky; }

// An obstacle to free space: on the ground and not drivable (a parked car, a wall, a kerb, a
// pedestrian). What collisions test, what an actor may be, what the labels' footprint rule looks
// for above the ground.
inline bool standsOnGround(SemanticClass c) {
  return isOnGround(c) && !isFreeSpace(c) && c != SemanticClass::kInvalid;
}

// The names used in scene files: invalid, drivable_ground, lane_marking, curb, wall, pillar,
// vehicle, vegetation, other_obstacle, ceiling, sky, pedestrian.
const char* semanticClassName(SemanticClass c);
std::optional<SemanticClass> semanticClassFromName(const std::string& name);
// The colour of a class in label visualisations, RGB.
std::array<uint8_t, 3> semanticClassColour(SemanticClass c);

}  // namespace vilivo::sim
