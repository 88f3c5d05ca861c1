#include "sim/dataset/rendered_sequence.h"

#include <map>
#include <optional>
#include <sstream>

#include "sim/trajectory/can_model.h"
#include "sim/trajectory/collision.h"
#include "sim/dataset/dataset_writer.h"
#include "sim/scene/gltf_loader.h"
#include "sim/scene/semantic_class.h"
#include "vilivo/core/error.h"
#include "vilivo/dataset/dataset_files.h"

namespace vilivo::sim {

ScenarioSequence buildSequence(const Scenario& scenario, const Scene& scene, int width, int height) {
  ScenarioSequence s{rigAtResolution(scenario.rig, width, height, scenario.file), buildTrajectory(scenario),
                     {}, {}, {}};
  checkTrajectoryOnGround(s.trajectory, groundBounds(scene, scenario.scene_path), scenario.file);
  if (scenario.check_collisions)
    checkTrajectoryCollisions(s.trajectory, ObstacleMap(scene), scenario.rig.vehicle, scenario.file);
  s.times = cameraTimes(scenario, s.trajectory);
  for (double t : s.times) s.ground_truth.push_back({t, s.trajectory.state(t).pose.toIsometry()});
  s.can = simulateCan(s.trajectory, scenario.noise, scenario.can_hz, scenario.seed, &scenario.perturbations);
  return s;
}

RenderOptions renderOptions(const Scenario& scenario) {
  RenderOptions ro;
  ro.sensor = scenario.camera;
  ro.seed = scenario.seed;
  ro.depth = scenario.output.depth;
  ro.free_space = true;
  return ro;
}

RenderedFrame FrameDelivery::deliver(size_t frame) const {
  const auto render = [&](size_t f) {
    if (prepare) prepare(f);
    const std::vector<CameraConditions> conditions = perturbations.cameraConditions(rig, times.at(f));
    RenderedFrame r = renderer.render(poses.at(f), f, conditions);
    if (perturbations.sun_glare.active())
      for (size_t c = 0; c < r.cameras.size(); ++c) {
        const Eigen::Isometry3d T_W_C =
            poses.at(f) * rig.cameras[c].T_B_C * (conditions.empty() ? Eigen::Isometry3d::Identity() : conditions[c].T_Ccal_C);
        for (const DirectionalLight& sun : scene.suns)
          perturbations.addSunGlare(rig.cameras[c], T_W_C, sun.direction_to_light.cast<double>(), &r.cameras[c].rgb);
      }
    return r;
  };
  RenderedFrame out = render(frame);
  std::map<size_t, RenderedFrame> sources;  // frozen images' source frames, each rendered once
  bool posed_elsewhere = false;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const CameraFault fault = perturbations.cameraFault(frame, c, rig.cameras[c].name);
    CameraImages& img = out.cameras[c];
    switch (fault) {
      case CameraFault::kNone:
        break;
      case CameraFault::kFrozen: {
        const size_t src = perturbations.frozenSource(frame, c, rig.cameras[c].name);
        auto it = sources.find(src);
        if (it == sources.end()) it = sources.emplace(src, render(src)).first;
        posed_elsewhere = true;
        img.rgb = it->second.cameras[c].rgb.clone();
        img.label = it->second.cameras[c].label.clone();
        if (!img.range_mm.empty()) img.range_mm = it->second.cameras[c].range_mm.clone();
        break;
      }
      case CameraFault::kMissing:
      case CameraFault::kBlack:
        if (fault == CameraFault::kMissing)
          img.rgb = cv::Mat();
        else
          img.rgb.setTo(cv::Scalar::all(0));
        img.label.setTo(cv::Scalar(static_cast<int>(SemanticClass::kInvalid)));
        if (!img.range_mm.empty()) img.range_mm.setTo(cv::Scalar(0));
        break;
    }
  }
  if (posed_elsewhere && prepare) prepare(frame);  // the scene as this frame has it, again
  return out;
}

SceneActors addActors(const Scenario& scenario, const AckermannTrajectory& ego, Scene* scene) {
  if (scenario.actors.empty()) return {};
  // The static scene's obstacles, before the actors join it.
  std::optional<ObstacleMap> obstacles;
  if (scenario.check_collisions) obstacles.emplace(*scene);
  SceneActors actors(scenario.actors, scene);
  // A vehicle actor's path against the static scene, as the ego's is.
  if (obstacles)
    for (const ActorMotion& m : actors.motions())
      if (m.path()) checkTrajectoryCollisions(*m.path(), *obstacles, m.spec().vehicle, m.spec().where);
  checkActorsClear(actors, ego, scenario.rig.vehicle, scenario.file);
  return actors;
}

RenderedSequence::RenderedSequence(const Scenario& scenario, int width, int height,
                                   RendererBackend renderer)
    : scenario_(scenario),
      scene_(loadGltfScene(scenario.scene_path)),
      sequence_(buildSequence(scenario_, scene_, width, height)) {
  // The numbers as a dataset's text files hold them, so that a run on the stream and a run on
  // the dataset `vilivo sim` writes see the same values, to the bit.
  sequence_.times = parseFramesCsv(formatFramesCsv(sequence_.times), scenario_.file);
  sequence_.can = parseOdometryCsv(formatOdometryCsv(sequence_.can), scenario_.file);
  for (const StampedPose& p : sequence_.ground_truth) {
    render_poses_.push_back(p.T_W_B);
    render_times_.push_back(p.timestamp);
  }
  std::istringstream tum(formatTum(sequence_.ground_truth));
  sequence_.ground_truth = parseTum(tum, scenario_.file);
  actors_ = addActors(scenario_, sequence_.trajectory, &scene_);
  RenderOptions ro = renderOptions(scenario_);
  ro.depth = false;
  ro.backend = renderer;
  ro.moving_meshes = actors_.movingMeshes();
  renderer_ = makeRenderer(scene_, sequence_.rig, ro);
}

RenderedSequence::~RenderedSequence() = default;

SequenceFrame RenderedSequence::frame(size_t frame) const {
  if (frame >= frameCount())
    throw InputError(scenario_.file, "frame", "a frame below " + std::to_string(frameCount()), std::to_string(frame));
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto prepare = [&](size_t f) {
    if (actors_.empty()) return;
    actors_.poseAt(render_times_[f], &scene_);
    renderer_->updateMovingMeshes();
  };
  const FrameDelivery delivery{*renderer_, scenario_.perturbations, sequence_.rig, scene_, render_poses_, render_times_,
                               prepare};
  RenderedFrame r = delivery.deliver(frame);
  SequenceFrame f;
  for (CameraImages& c : r.cameras) {
    f.rgb.push_back(std::move(c.rgb));
    f.label.push_back(std::move(c.label));
  }
  f.free_space = std::move(r.free_space);
  return f;
}

}  // namespace vilivo::sim
