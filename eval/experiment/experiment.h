// An experiment: the odometry in several modes over one pass of a sequence (a dataset folder or a
// scenario rendered on the fly), each mode evaluated against the sequence's ground truth and
// written into the results tree that `vilivo dashboard` reads (docs/dashboard.md):
//
//   RESULTS/<scenario>/<mode folder>/<run>/
//     run.json         commit, time, scenario, mode, segmenter, frames, the source
//     metrics.json     the evaluation (docs/eval-metrics.md), with samples for the plots
//     trajectory.tum   keyframes.tum   diagnostics.csv   (as `vilivo run` writes them)
//     groundtruth.tum  the ground truth at the processed frames
//
// The mode folders carry the paper's names: scan-only, feature-only, scan+feature, and odometry
// for the CAN dead reckoning alone. This is what `vilivo experiment` does; the README's demo, the
// end-to-end tests and the paper reproduction are built on it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eval/evaluation.h"
#include "vilivo/dataset/frame_source.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo::eval {

struct ExperimentOptions {
  std::string results_dir;    // RESULTS
  std::string scenario_name;  // the scenario folder
  std::string run_name;       // the run folder
  std::string commit = "unknown";
  std::string source;         // recorded in run.json (the dataset folder or scenario file)
  std::string renderer;       // recorded in run.json when a scenario is rendered on the fly
  OdometryOptions odometry;
  std::vector<std::string> modes = {"scan", "feature", "fused", "odometry"};
  // ATE after a position-and-yaw alignment: the odometry is planar, and a straight run leaves an
  // SE(3) alignment free to roll about the line (ATE rot of 180 degrees for a perfect estimate).
  EvalOptions eval = [] {
    EvalOptions e;
    e.alignment = AlignmentType::kPosYaw;
    return e;
  }();
  std::function<void(size_t, size_t)> progress;  // frames done, frames total
  // One point of a sweep (`vilivo experiment --sweep`), recorded in run.json's "sweep" for the
  // dashboard's robustness curves; empty field: not a sweep.
  struct SweepPoint {
    std::string scenario;  // the scenario swept (its own folder name)
    std::string field;     // the scenario field set
    double value = 0.0;
  } sweep;
};

struct ModeResult {
  std::string mode;    // scan, feature, fused, odometry
  std::string folder;  // scan-only, ...
  std::string dir;     // RESULTS/<scenario>/<folder>/<run>
  EvalResult evaluation;
  double re_trans_perc_mean = 0.0;     // mean over the lengths of the RE translation mean (%)
  double re_rot_deg_per_m_mean = 0.0;  // likewise, rotation (deg/m)
  double frame_ms_median = 0.0;        // the pipeline's time per frame (0 for odometry)
  double segmentation_iou_mean = -1.0; // over the frames with a free-space reference; -1: none
  double segmentation_iou_labels_mean = -1.0;  // against the carried labels; -1: none
  size_t fallbacks = 0;                // frames that fell back to the odometry
  size_t keyframes = 0;
  size_t missing_images = 0;           // camera images missing or unreadable, over the frames
  size_t dead_images = 0;              // missing, frozen or black, over the frames
  size_t camera_images = 0;            // camera images the frames should have had
};

// The results-tree folder of a mode name.
std::string modeFolderName(const std::string& mode);

// Throws InputError for a sequence without ground truth, an unknown mode, or an empty name.
std::vector<ModeResult> runExperiment(const FrameSource& source, const ExperimentOptions& options);

// The results as a fixed-width table (one line per mode), as `vilivo experiment` prints it.
std::string formatExperimentTable(const std::vector<ModeResult>& results);

// "2026-12-16T10:15:00Z": now, in UTC.
std::string utcTimeNow();

}  // namespace vilivo::eval
