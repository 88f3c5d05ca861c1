// The models of a scenario's moving actors (docs/scenario-format.md#actors): Scenes whose meshes
// are in the actor's own frame A: x forward, y left, z up, the origin on the ground (a vehicle's
// rear axle centre, as for the ego vehicle; a pedestrian's point between the feet).
//
//  - proceduralCar: a car with the shape a free-space contour sees on a real one: a body rounded
//    in plan (corners of 0.25-0.45 m radius), raised 0.25-0.3 m off the ground on four cylindrical
//    wheels standing out of it at the corners, bumpers, and a greenhouse narrower than the body
//    with sloped windscreen and rear window; length, width, height and paint from the seed.
//  - proceduralPedestrian: legs, torso, arms and head, 1.6-1.9 m tall.
//  - appendActorModel: a model's meshes, materials and textures appended to a scene (the meshes'
//    vertices still in A: the scenario's actors pose them per frame).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace vilivo::sim {

struct CarShape {
  float length = 4.5f, width = 1.8f, height = 1.5f;
  float wheelbase = 2.7f, rear_overhang = 0.9f;  // rear axle to the rear bumper
  float ground_clearance = 0.28f;
  float wheel_radius = 0.32f;
  int paint = 0;  // index into the palette
};

// The shape of a car drawn from `seed` and `index` (4.0-4.9 m long, 1.72-1.9 m wide, 1.4-1.65 m high).
CarShape randomCarShape(uint64_t seed, int index);
Scene proceduralCar(const CarShape& shape, const std::string& name);
Scene proceduralPedestrian(uint64_t seed, int index, const std::string& name);

// The footprint of a model: the bounds of its meshes in x and y (A frame).
void modelFootprint(const Scene& model, Eigen::Vector2f* lo, Eigen::Vector2f* hi);

// Appends the model's meshes (named "<prefix>/<mesh name>", with `semantic_class` where given),
// materials and textures to `scene`; returns the appended meshes' indices.
std::vector<size_t> appendActorModel(Scene* scene, const Scene& model, const std::string& prefix,
                                     std::optional<SemanticClass> semantic_class = std::nullopt);

}  // namespace vilivo::sim
