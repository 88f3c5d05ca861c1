// The models of a scenario's moving actors (docs/scenario-format.md#actors): Scenes whose meshes
// are in the actor's own frame A: x forward, y left, z up, the origin on the ground (a vehicle's
// rear axle centre, as for the ego vehicle; a pedestrian's point between the feet).
//
//  - proceduralCar: a car with the shape a free-space contour sees on a real one: a body rounded
//    in plan (corners of 0.25-0.45 m radius) with its sill 0.13-0.23 m off the ground, four
//    cylindrical wheels in round wheel arches cut into its sides, bumpers standing proud of it, a
//    greenhouse of glass (smooth: it mirrors the sky) narrower than the body with sloped
//    windscreen and rear window; one of four body types (hatchback, saloon, SUV, van) with its own
//    proportions; length, width, height, clearance, wheel size and paint from the seed.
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

enum class CarBody { kHatchback, kSaloon, kSuv, kVan };

struct CarShape {
  CarBody body = CarBody::kSaloon;
  float length = 4.5f, width = 1.8f, height = 1.5f;  // the body's, bumpers not counted (4 cm each end)
  float wheelbase = 2.7f, rear_overhang = 0.9f;  // rear axle to the rear bumper
  float ground_clearance = 0.15f;  // under the sill
  float wheel_radius = 0.32f;
  int paint = 0;  // index into the palette
};

// The shape of a car drawn from `seed` and `index`: a body type, then its proportions (3.8-4.9 m
// long, 1.7-1.92 m wide, 1.4-1.95 m high, docs/scene-format.md#generated-scenes has the table).
CarShape randomCarShape(uint64_t seed, int index);
// The same from seven uniform numbers in [0, 1) (body type, length, width, height, clearance,
// wheel radius, paint), for callers with a random stream of their own.
CarShape carShapeFromUniforms(const double u[7]);
const char* carBodyName(CarBody body);
Scene proceduralCar(const CarShape& shape, const std::string& name);
Scene proceduralPedestrian(uint64_t seed, int index, const std::string& name);

// The footprint of a model: the bounds of its meshes in x and y (A frame).
void modelFootprint(const Scene& model, Eigen::Vector2f* lo, Eigen::Vector2f* hi);

// Appends the model's meshes (named "<prefix>/<mesh name>", with `semantic_class` where given),
// materials and textures to `scene`; returns the appended meshes' indices.
std::vector<size_t> appendActorModel(Scene* scene, const Scene& model, const std::string& prefix,
                                     std::optional<SemanticClass> semantic_class = std::nullopt);

}  // namespace vilivo::sim
