#include "sim/trajectory/actors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/scene/actor_models.h"
#include "sim/scene/gltf_loader.h"
#include "sim/trajectory/collision.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

std::string fmt2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

}  // namespace

Scene actorModel(const ActorSpec& spec, size_t index) {
  if (spec.model == "car") return proceduralCar(randomCarShape(spec.seed, static_cast<int>(index)), spec.name);
  if (spec.model == "pedestrian") return proceduralPedestrian(spec.seed, static_cast<int>(index), spec.name);
  return loadGltfScene(spec.model);
}

ActorMotion::ActorMotion(const ActorSpec& spec) : spec_(spec) {
  if (spec.kind == ActorSpec::Kind::kVehicle) {
    try {
      path_ = std::make_shared<AckermannTrajectory>(spec.start, spec.manoeuvres, spec.vehicle, spec.limits, spec.speed,
                                                    spec.where);
    } catch (const InputError& e) {
      // The profile's errors name speed.max or a manoeuvre; here they are the actor's.
      const std::string field = e.field().rfind(spec.field, 0) == 0 ? e.field() : spec.field + "." + e.field();
      throw InputError(e.file(), field, e.expected(), e.found());
    }
  } else {
    cumulative_.push_back(0.0);
    for (size_t i = 1; i < spec.points.size(); ++i)
      cumulative_.push_back(cumulative_.back() + (spec.points[i] - spec.points[i - 1]).norm());
  }
}

double ActorMotion::endTime() const {
  if (path_) return spec_.start_time_s + path_->duration();
  return spec_.start_time_s + cumulative_.back() / spec_.walking_speed;
}

SE2 ActorMotion::groundPose(double t) const {
  const double tau = std::max(0.0, t - spec_.start_time_s);
  if (path_) return path_->state(tau).pose;
  const double s = std::min(tau * spec_.walking_speed, cumulative_.back());
  size_t i = std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin();
  i = std::clamp<size_t>(i, 1, cumulative_.size() - 1);
  const Eigen::Vector2d a = spec_.points[i - 1], b = spec_.points[i];
  const double len = cumulative_[i] - cumulative_[i - 1];
  const double u = len > 0.0 ? (s - cumulative_[i - 1]) / len : 0.0;
  const Eigen::Vector2d d = b - a;
  return SE2(a + u * d, std::atan2(d.y(), d.x()));
}

Eigen::Isometry3d ActorMotion::pose(double t) const {
  const SE2 g = groundPose(t);
  Eigen::Isometry3d T = g.toIsometry();
  if (!path_) {
    // The body rises and falls twice a stride (once a step) while walking.
    const double tau = t - spec_.start_time_s;
    const double s = std::clamp(tau * spec_.walking_speed, 0.0, cumulative_.back());
    const bool walking = tau > 0.0 && s < cumulative_.back();
    if (walking) T.translation().z() += spec_.gait_bob_m * std::pow(std::sin(2.0 * M_PI * s / spec_.stride_m), 2);
  }
  return T;
}

SceneActors::SceneActors(const std::vector<ActorSpec>& actors, Scene* scene) {
  for (size_t i = 0; i < actors.size(); ++i) {
    const ActorSpec& a = actors[i];
    motions_.emplace_back(a);
    const Scene model = actorModel(a, i);
    Eigen::Vector2f lo, hi;
    modelFootprint(model, &lo, &hi);
    footprints_.emplace_back(lo, hi);
    meshes_.push_back(appendActorModel(scene, model, "actor/" + a.name, a.semantic_class));
    for (size_t m : meshes_.back()) {
      moving_.push_back(m);
      rest_.push_back(scene->meshes[m]);
    }
  }
}

void SceneActors::poseAt(double t, Scene* scene) const {
  size_t k = 0;
  for (size_t a = 0; a < motions_.size(); ++a) {
    const Eigen::Affine3f T = motions_[a].pose(t).cast<float>();
    const Eigen::Matrix3f R = T.linear();
    for (size_t m : meshes_[a]) {
      const Mesh& rest = rest_[k++];
      Mesh& mesh = scene->meshes[m];
      for (size_t v = 0; v < rest.positions.size(); ++v) mesh.positions[v] = T * rest.positions[v];
      for (size_t v = 0; v < rest.normals.size(); ++v) mesh.normals[v] = R * rest.normals[v];
    }
  }
}

void checkActorsClear(const SceneActors& actors, const AckermannTrajectory& ego, const VehicleParams& vehicle,
                      const std::string& where) {
  const Eigen::Vector2d ego_lo(-vehicle.rear_overhang, -0.5 * vehicle.width);
  const Eigen::Vector2d ego_hi(vehicle.length - vehicle.rear_overhang, 0.5 * vehicle.width);
  const auto pose = [](const SE2& p) {
    return "x " + fmt2(p.x()) + " y " + fmt2(p.y()) + " yaw " + fmt2(p.theta() * 180 / M_PI) + " deg";
  };
  const size_t n = actors.motions().size();
  std::vector<SE2> at(n);
  std::vector<std::array<Eigen::Vector2d, 4>> boxes(n);
  for (double t = 0.0; t <= ego.duration() + 1e-9; t += 0.05) {
    const SE2 e = ego.state(t).pose;
    const auto ego_box = rectangleCorners(e, ego_lo, ego_hi);
    for (size_t i = 0; i < n; ++i) {
      const ActorMotion& m = actors.motions()[i];
      at[i] = m.groundPose(t);
      const auto& [lo, hi] = actors.footprints()[i];
      boxes[i] = rectangleCorners(at[i], lo.cast<double>(), hi.cast<double>());
      const std::string at_where = m.spec().where.empty() ? where : m.spec().where;
      if (quadsOverlap(ego_box, boxes[i]))
        throw InputError(at_where, m.spec().field, "an actor whose footprint keeps clear of the ego vehicle's",
                         "'" + m.spec().name + "' meets it at t = " + fmt2(t) + " s (ego " + pose(e) + ", actor " +
                             pose(at[i]) + ")");
      for (size_t j = 0; j < i; ++j)
        if (quadsOverlap(boxes[j], boxes[i]))
          throw InputError(at_where, m.spec().field, "an actor whose footprint keeps clear of the other actors'",
                           "'" + m.spec().name + "' meets '" + actors.motions()[j].spec().name + "' at t = " + fmt2(t) +
                               " s (" + pose(at[i]) + " and " + pose(at[j]) + ")");
    }
  }
}

}  // namespace vilivo::sim
