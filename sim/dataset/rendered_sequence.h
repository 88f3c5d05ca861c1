// A scenario as a sequence: the setup the dataset writer writes as its fixed files (the rig at
// the chosen resolution, the camera frame times, the ground truth at those times, the CAN
// samples), and RenderedSequence, a FrameSource that renders each frame when the odometry asks
// for it. Long experiments (the paper reproduction, benchmarks) run on it without storing
// images; with PNG output the frames are the very pixels `vilivo sim` would write.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sim/trajectory/ackermann_path.h"
#include "sim/render/renderer.h"
#include "sim/trajectory/scenario.h"
#include "sim/scene/scene.h"
#include "vilivo/dataset/frame_source.h"

namespace vilivo::sim {

struct ScenarioSequence {
  Rig rig;                     // at the requested resolution
  AckermannTrajectory trajectory;
  std::vector<double> times;   // camera frames
  Trajectory ground_truth;     // T_W_B at each camera frame
  std::vector<CanSample> can;  // the simulated CAN/gyro samples
};

// Throws InputError for an infeasible scenario, a path that collides with the scene (unless the
// scenario turns the check off) or a resolution whose aspect differs from the rig's.
ScenarioSequence buildSequence(const Scenario& scenario, const Scene& scene, int width = 0, int height = 0);

// The render options of a scenario (sensor model, seed, outputs), the same for the writer and
// the stream.
RenderOptions renderOptions(const Scenario& scenario);

using Poses = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

// A frame as the car's cameras deliver it, the same for the writer and the stream: rendered with
// the perturbations' camera conditions (mounts, exposure) at its time, the sun's glare added, then
// each camera's fault applied (Perturbations::cameraFault, kNone for most): a missing image is empty, a black one
// zeros, a frozen one the image of its source frame; the labels follow the image (a frozen image's
// are its source's, a missing or black image's all kInvalid: the camera saw nothing). The free
// space stays exact.
struct FrameDelivery {
  const FrameRenderer& renderer;
  const Perturbations& perturbations;
  const Rig& rig;              // the calibration; the true mounts are the perturbations'
  const Scene& scene;          // its suns, for the glare
  const Poses& poses;          // the exact T_W_B of every frame
  const std::vector<double>& times;  // and its time
  std::function<void(size_t)> prepare = {};  // called before frame f renders (the actors posed for it)

  RenderedFrame deliver(size_t frame) const;
};

// The scenario's actors appended to `scene` (the static scene the ego's path was checked against),
// with the authoring checks: a vehicle actor's path against the static scene (with
// check_collisions), every actor against the ego along `ego` and against the others; throws
// InputError naming the actor otherwise.
SceneActors addActors(const Scenario& scenario, const AckermannTrajectory& ego, Scene* scene);

class RenderedSequence final : public FrameSource {
 public:
  // width x height: 0 x 0 for the rig's resolution.
  explicit RenderedSequence(const Scenario& scenario, int width = 0, int height = 0,
                            RendererBackend renderer = RendererBackend::kEmbree);
  ~RenderedSequence() override;
  RenderedSequence(const RenderedSequence&) = delete;
  RenderedSequence& operator=(const RenderedSequence&) = delete;

  const std::string& where() const override { return scenario_.file; }
  const Rig& rig() const override { return sequence_.rig; }
  size_t frameCount() const override { return sequence_.times.size(); }
  double timestamp(size_t frame) const override { return sequence_.times.at(frame); }
  const std::vector<CanSample>& odometry() const override { return sequence_.can; }
  const Trajectory& groundTruth() const override { return sequence_.ground_truth; }
  SequenceFrame frame(size_t frame) const override;

  const Scenario& scenario() const { return scenario_; }
  // The scene with the actors' meshes where the last frame rendered put them.
  const Scene& scene() const { return scene_; }
  const SceneActors& actors() const { return actors_; }
  const AckermannTrajectory& trajectory() const { return sequence_.trajectory; }

 private:
  Scenario scenario_;
  mutable Scene scene_;        // the actors move in it, frame by frame
  ScenarioSequence sequence_;  // times, CAN and ground truth as the dataset's files round them
  SceneActors actors_;
  mutable std::mutex mutex_;   // one frame at a time: the actors' poses are shared state
  Poses render_poses_;                // exact
  std::vector<double> render_times_;  // exact
  std::unique_ptr<FrameRenderer> renderer_;
};

}  // namespace vilivo::sim
