#include "eval/experiment/experiment.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "eval/metrics_json.h"
#include "eval/statistics.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/path_policy.h"

namespace vilivo::eval {

namespace fs = std::filesystem;

std::string modeFolderName(const std::string& mode) {
  if (mode == "scan") return "scan-only";
  if (mode == "feature") return "feature-only";
  if (mode == "fused") return "scan+feature";
  if (mode == "odometry") return "odometry";
  throw InputError("", "--modes", "scan, feature, fused or odometry", "'" + mode + "'");
}

std::string utcTimeNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

// The ground truth at the processed frames (the estimate's stamps), for the dashboard's plots.
Trajectory groundTruthAt(const Trajectory& gt, const Trajectory& est) {
  Trajectory out;
  size_t j = 0;
  for (const StampedPose& p : est) {
    while (j + 1 < gt.size() && std::abs(gt[j + 1].timestamp - p.timestamp) <= std::abs(gt[j].timestamp - p.timestamp)) ++j;
    if (!gt.empty() && (out.empty() || out.back().timestamp != gt[j].timestamp)) out.push_back(gt[j]);
  }
  return out;
}

}  // namespace

std::vector<ModeResult> runExperiment(const FrameSource& source, const ExperimentOptions& options) {
  if (source.groundTruth().empty())
    throw InputError(source.where() + "/groundtruth.tum", "", "a ground truth to evaluate against", "none");
  if (options.results_dir.empty()) throw InputError("", "-o", "a results folder");
  for (const auto& [value, field] : {std::pair{&options.scenario_name, "--name"}, std::pair{&options.run_name, "--run"}})
    checkPathComponent(*value, "", field);
  std::vector<std::string> folders;
  for (const std::string& m : options.modes) {
    folders.push_back(modeFolderName(m));
    if (std::count(options.modes.begin(), options.modes.end(), m) > 1)
      throw InputError("", "--modes", "each mode once", "'" + m + "' twice");
  }

  const std::vector<OdometryRun> runs = runOdometryModes(source, options.odometry, options.modes, options.progress);
  const std::string time = utcTimeNow();
  std::vector<ModeResult> results;
  for (size_t i = 0; i < runs.size(); ++i) {
    const OdometryRun& run = runs[i];
    ModeResult r;
    r.mode = options.modes[i];
    r.folder = folders[i];
    r.dir = (fs::path(options.results_dir) / options.scenario_name / r.folder / options.run_name).string();
    fs::create_directories(r.dir);
    writeOdometryRun(r.dir, run);
    const Trajectory gt = groundTruthAt(source.groundTruth(), run.trajectory);
    writeTum(r.dir + "/groundtruth.tum", gt);

    EvalOptions eo = options.eval;
    eo.gt_name = source.where() + " ground truth";
    eo.est_name = r.dir + "/trajectory.tum";
    r.evaluation = evaluate(gt, run.trajectory, eo);
    const nlohmann::json metrics = metricsToJson(r.evaluation);
    writeFileAtomic(r.dir + "/metrics.json", metrics.dump(1) + "\n");
    const auto flat = flattenMetrics(metrics);
    if (auto it = flat.find("summary.re_trans_perc_mean"); it != flat.end()) r.re_trans_perc_mean = it->second;
    if (auto it = flat.find("summary.re_rot_deg_per_m_mean"); it != flat.end()) r.re_rot_deg_per_m_mean = it->second;
    std::vector<double> ms;
    double iou_sum = 0.0, iou_labels_sum = 0.0;
    size_t iou_frames = 0, iou_labels_frames = 0;
    for (const PipelineFrame& f : run.frames) {
      ms.push_back(f.t_total_ms);
      r.fallbacks += f.tracker.fallback != Fallback::kNone;
      r.missing_images += static_cast<size_t>(f.missing_images);
      r.dead_images += static_cast<size_t>(f.missing_images + f.frozen_images + f.black_images);
      r.camera_images += source.rig().cameras.size();
      if (f.segmentation_iou >= 0.0) {
        iou_sum += f.segmentation_iou;
        ++iou_frames;
      }
      if (f.segmentation_iou_labels >= 0.0) {
        iou_labels_sum += f.segmentation_iou_labels;
        ++iou_labels_frames;
      }
    }
    if (iou_frames > 0) r.segmentation_iou_mean = iou_sum / iou_frames;
    if (iou_labels_frames > 0) r.segmentation_iou_labels_mean = iou_labels_sum / iou_labels_frames;
    r.frame_ms_median = computeStatistics(std::move(ms)).median;
    r.keyframes = run.keyframes.size();

    nlohmann::json j;
    j["commit"] = options.commit;
    j["time"] = time;
    j["scenario"] = options.scenario_name;
    j["mode"] = r.folder;
    j["source"] = options.source.empty() ? source.where() : options.source;
    if (!options.renderer.empty()) j["renderer"] = options.renderer;
    j["segmenter"] = r.mode == "odometry" ? "none" : options.odometry.segmenter;
    j["frames"] = run.trajectory.size();
    j["keyframes"] = r.keyframes;
    j["odometry_fallbacks"] = r.fallbacks;
    j["frame_ms_median"] = r.frame_ms_median;
    if (r.segmentation_iou_mean >= 0.0) j["segmentation_iou_mean"] = r.segmentation_iou_mean;
    if (r.segmentation_iou_labels_mean >= 0.0) j["segmentation_iou_labels_mean"] = r.segmentation_iou_labels_mean;
    if (r.mode != "odometry") j["dead_camera_images"] = r.dead_images;
    if (!options.sweep.field.empty())
      j["sweep"] = {{"scenario", options.sweep.scenario}, {"field", options.sweep.field}, {"value", options.sweep.value}};
    writeFileAtomic(r.dir + "/run.json", j.dump(2) + "\n");
    results.push_back(std::move(r));
  }
  return results;
}

std::string formatExperimentTable(const std::vector<ModeResult>& results) {
  std::string s = "mode            ATE trans (m)  ATE rot (deg)  RE trans (%)  RE rot (deg/m)  keyframes  fallbacks  ms/frame\n";
  char line[256];
  for (const ModeResult& r : results) {
    std::snprintf(line, sizeof line, "%-14s  %13.4f  %13.4f  %12.3f  %14.4f  %9zu  %9zu  %8.1f\n", r.folder.c_str(),
                  r.evaluation.ate_trans.rmse, r.evaluation.ate_rot.rmse, r.re_trans_perc_mean,
                  r.re_rot_deg_per_m_mean, r.keyframes, r.fallbacks, r.frame_ms_median);
    s += line;
  }
  return s;
}

}  // namespace vilivo::eval
