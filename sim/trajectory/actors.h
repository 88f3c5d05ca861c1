// A scenario's moving actors (docs/scenario-format.md#actors): vehicles driving an Ackermann path
// of their own (the ego vehicle's manoeuvre syntax) and pedestrians walking a polyline with a gait
// bob, each with a model (sim/scene/actor_models.h, or a glTF file) and a semantic class.
//
//   ActorMotion   where an actor is at time t (it waits at its start until start_time_s, and
//                 stays where its path ends);
//   SceneActors   the actors' models appended to a scene, and posed in it for a frame: their
//                 meshes' vertices and normals moved to the world (the renderer's updateMeshes()
//                 then takes them; the labels and the exact free space follow);
//   checkActorsClear   the authoring check: an actor's footprint that meets the ego vehicle's
//                 or another actor's is an InputError naming the actor, the time and both poses.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/trajectory/ackermann_path.h"

namespace vilivo::sim {

struct ActorSpec {
  enum class Kind { kVehicle, kPedestrian };
  std::string name;      // unique among the scenario's actors
  Kind kind = Kind::kVehicle;
  std::string model;     // "car", "pedestrian" or a resolved glTF path (vertices in the actor frame)
  SemanticClass semantic_class = SemanticClass::kVehicle;
  uint64_t seed = 0;     // the procedural model's shape and colours
  double start_time_s = 0.0;
  std::string where;     // "file:line" of the actor, for errors
  std::string field;     // "actors[2]"
  // kVehicle
  SE2 start;
  std::vector<Manoeuvre> manoeuvres;
  MotionLimits limits;
  SpeedTargets speed;
  VehicleParams vehicle;  // wheelbase and steering limit of its path (from the model's shape)
  // kPedestrian
  std::vector<Eigen::Vector2d> points;
  double walking_speed = 1.3;  // m/s
  double gait_bob_m = 0.03;    // the body's rise and fall over a stride
  double stride_m = 1.4;       // two steps
};

// The model of an actor: the procedural car or pedestrian it names, or its glTF file.
Scene actorModel(const ActorSpec& spec, size_t index);

class ActorMotion final {
 public:
  // Throws InputError (the actor's file:line and field) for a path its vehicle cannot drive.
  explicit ActorMotion(const ActorSpec& spec);
  // T_W_A: the actor frame in the world at time t (seconds of the scenario).
  Eigen::Isometry3d pose(double t) const;
  SE2 groundPose(double t) const;
  double endTime() const;  // when it stops for good
  const ActorSpec& spec() const { return spec_; }
  const AckermannTrajectory* path() const { return path_.get(); }  // vehicles; null for pedestrians

 private:
  ActorSpec spec_;
  std::shared_ptr<const AckermannTrajectory> path_;  // vehicles
  std::vector<double> cumulative_;                  // pedestrians: distance at each point
};

class SceneActors final {
 public:
  SceneActors() = default;
  // Appends every actor's model to `scene` (meshes named "actor/<name>/...").
  SceneActors(const std::vector<ActorSpec>& actors, Scene* scene);

  bool empty() const { return motions_.empty(); }
  const std::vector<ActorMotion>& motions() const { return motions_; }
  // The scene's meshes that move, for the renderer.
  const std::vector<size_t>& movingMeshes() const { return moving_; }
  // Each actor's footprint in its frame (the model's x, y bounds).
  const std::vector<std::pair<Eigen::Vector2f, Eigen::Vector2f>>& footprints() const { return footprints_; }
  // Moves the actors' meshes in `scene` (the one they were appended to) to their poses at t.
  void poseAt(double t, Scene* scene) const;

 private:
  std::vector<ActorMotion> motions_;
  std::vector<std::vector<size_t>> meshes_;  // per actor, its meshes in the scene
  std::vector<Mesh> rest_;                   // every moving mesh in its actor's frame, in moving_ order
  std::vector<size_t> moving_;
  std::vector<std::pair<Eigen::Vector2f, Eigen::Vector2f>> footprints_;
};

// Whether the ego vehicle's footprint (along `ego`, every 0.05 s) keeps clear of every actor's, and
// the actors' of each other's; throws InputError naming the actor's file:line and field, the other,
// the time and both poses otherwise.
void checkActorsClear(const SceneActors& actors, const AckermannTrajectory& ego, const VehicleParams& vehicle,
                      const std::string& where);

}  // namespace vilivo::sim
