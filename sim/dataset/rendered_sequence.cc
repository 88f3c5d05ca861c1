#include "sim/dataset/rendered_sequence.h"

#include <sstream>

#include "sim/trajectory/can_model.h"
#include "sim/trajectory/collision.h"
#include "sim/dataset/dataset_writer.h"
#include "sim/scene/gltf_loader.h"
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
  s.can = simulateCan(s.trajectory, scenario.noise, scenario.can_hz, scenario.seed);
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

RenderedSequence::RenderedSequence(const Scenario& scenario, int width, int height,
                                   RendererBackend renderer)
    : scenario_(scenario),
      scene_(loadGltfScene(scenario.scene_path)),
      sequence_(buildSequence(scenario_, scene_, width, height)) {
  // The numbers as a dataset's text files hold them, so that a run on the stream and a run on
  // the dataset `vilivo sim` writes see the same values, to the bit.
  sequence_.times = parseFramesCsv(formatFramesCsv(sequence_.times), scenario_.file);
  sequence_.can = parseOdometryCsv(formatOdometryCsv(sequence_.can), scenario_.file);
  for (const StampedPose& p : sequence_.ground_truth) render_poses_.push_back(p.T_W_B);
  std::istringstream tum(formatTum(sequence_.ground_truth));
  sequence_.ground_truth = parseTum(tum, scenario_.file);
  RenderOptions ro = renderOptions(scenario_);
  ro.depth = false;
  ro.backend = renderer;
  renderer_ = makeRenderer(scene_, sequence_.rig, ro);
}

RenderedSequence::~RenderedSequence() = default;

SequenceFrame RenderedSequence::frame(size_t frame) const {
  if (frame >= frameCount())
    throw InputError(scenario_.file, "frame", "a frame below " + std::to_string(frameCount()), std::to_string(frame));
  RenderedFrame r = renderer_->render(render_poses_[frame], frame);
  SequenceFrame f;
  for (CameraImages& c : r.cameras) {
    f.rgb.push_back(std::move(c.rgb));
    f.label.push_back(std::move(c.label));
  }
  f.free_space = std::move(r.free_space);
  return f;
}

}  // namespace vilivo::sim
