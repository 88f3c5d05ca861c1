// ViLiVO end to end on a dataset: per frame the surround view of the four cameras, the free-space
// segmentation, the virtual LiDAR scan and the ground features (the front end), then the pose
// tracker (the back end). This is what `vilivo run` does; it reads sequences through FrameSource
// (a dataset folder, or frames rendered in the same process) and knows nothing of the simulator.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vilivo/backend/pose_tracker.h"
#include "vilivo/core/tum.h"
#include "vilivo/dataset/frame_source.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/virtual_lidar.h"

namespace vilivo {

// How far the frames may reach beyond the CAN's first and last sample (s).
inline constexpr double kCanCoverageSlack = 0.5;


struct OdometryOptions {
  TrackerParams tracker;
  // "ground-truth" (the dataset's label images carried into the bird's-eye view), "noisy"
  // (the same with the CNN-like error model of `noise`) or "onnx" (a learned model, `onnx_model`,
  // empty for the shipped one; vilivo/frontend/onnx_segmenter.h).
  std::string segmenter = "noisy";
  SegmentationNoiseParams noise;
  std::string onnx_model;
  // How the bird's-eye view is made (with GroundMapping::kHomography, the rig must have its
  // homographies: requireGroundHomographies).
  SurroundViewOptions surround_view;
  VirtualLidarParams lidar;
  GroundFeatureParams features;
  size_t first_frame = 0;
  size_t end_frame = static_cast<size_t>(-1);  // exclusive; clamped to the dataset
};

// The front end's timings and findings of one frame, beside the tracker's diagnostics.
struct PipelineFrame {
  FrameDiagnostics tracker;
  int missing_images = 0;        // camera images missing or unreadable (treated as black)
  // Camera images that came but carry nothing of this instant, found and treated as missing: a
  // frozen image (the same bytes as the camera's last good one: a live sensor's noise never
  // repeats) and a black one (every byte 0).
  int frozen_images = 0, black_images = 0;
  double segmentation_iou = -1;  // against the exact free space, where the dataset has it
  double segmentation_iou_labels = -1;  // against the labels carried into the view (the
                                        // segmenter's own error), where the dataset has labels
  // t_read_ms: getting the frame's images from the source (PNG decoding, or rendering), which a
  // car's cameras would hand over for free; t_total_ms: the odometry itself (front end and this
  // tracker), reading excluded.
  double t_read_ms = 0.0;
  double t_surround_ms = 0.0, t_segment_ms = 0.0, t_lidar_ms = 0.0, t_features_ms = 0.0;
  double t_total_ms = 0.0;
};

struct OdometryRun {
  Trajectory trajectory;  // T_W_B at every processed frame
  Trajectory keyframes;
  std::vector<PipelineFrame> frames;
};

// Runs the odometry in options.tracker.mode. The first pose is the sequence's ground truth at the
// first frame where it has one, the identity otherwise. progress(frames_done, frames_total) is
// called after each frame.
OdometryRun runOdometry(const FrameSource& source, const OdometryOptions& options,
                        const std::function<void(size_t, size_t)>& progress = {});

// The mode names: the tracker's "scan", "feature" and "fused", and "odometry", the vehicle's CAN
// dead reckoning alone (the motion prediction integrated from the first pose), the baseline that
// every mode must beat.
const std::vector<std::string>& odometryModeNames();

// Several modes over one pass of the sequence: each frame is read (or rendered) once and its front
// end computed once, then handed to one tracker per mode, so the modes see identical
// measurements. The result is in the order of `modes`; options.tracker.mode is ignored. Throws
// InputError for an unknown mode name.
std::vector<OdometryRun> runOdometryModes(const FrameSource& source, const OdometryOptions& options,
                                          const std::vector<std::string>& modes,
                                          const std::function<void(size_t, size_t)>& progress = {});

// trajectory.tum, keyframes.tum and diagnostics.csv (one line per frame, a header naming the
// columns) in `dir`, atomically.
void writeOdometryRun(const std::string& dir, const OdometryRun& run);

}  // namespace vilivo
