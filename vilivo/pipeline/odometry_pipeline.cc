#include "vilivo/pipeline/odometry_pipeline.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "vilivo/backend/motion_prediction.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/frontend/free_space_segmenter.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Isometry3d toIsometry(const SE2& T) { return T.toIsometry(); }

}  // namespace

OdometryRun runOdometry(const DatasetReader& dataset, const OdometryOptions& options,
                        const std::function<void(size_t, size_t)>& progress) {
  const Rig& rig = dataset.rig();
  requireSurroundCameras(rig, dataset.dir() + "/calibration/rig.yaml");
  if (options.segmenter != "ground-truth" && options.segmenter != "noisy")
    throw InputError("", "--segmenter", "ground-truth or noisy", "'" + options.segmenter + "'");
  const SurroundView view(rig);
  const GroundTruthSegmenter truth(view);
  const NoisySegmenter noisy(truth, options.noise);
  const FreeSpaceSegmenter& segmenter =
      options.segmenter == "noisy" ? static_cast<const FreeSpaceSegmenter&>(noisy) : truth;
  const VirtualLidar lidar(view.grid(), options.lidar);
  const GroundFeatureExtractor extractor(view.grid(), options.features);
  if (dataset.odometry().empty())
    throw InputError(dataset.dir() + "/odometry.csv", "", "CAN samples", "none");
  const MotionPrediction odometry(dataset.odometry(), rig.vehicle.wheelbase);

  const size_t first = std::min(options.first_frame, dataset.frameCount());
  const size_t end = std::min(options.end_frame, dataset.frameCount());
  if (first >= end) throw InputError(dataset.dir(), "frames", "at least one frame in the range");
  SE2 T_W_B0;
  const Trajectory& gt = dataset.groundTruth();
  if (!gt.empty()) {
    // The ground-truth pose closest in time to the first frame.
    const double t0 = dataset.timestamp(first);
    const StampedPose* best = &gt.front();
    for (const StampedPose& p : gt)
      if (std::abs(p.timestamp - t0) < std::abs(best->timestamp - t0)) best = &p;
    T_W_B0 = SE2::fromIsometry(best->T_W_B);
  }
  PoseTracker tracker(odometry, options.tracker, T_W_B0);

  OdometryRun run;
  std::vector<cv::Mat> images(rig.cameras.size()), labels(rig.cameras.size());
  cv::Mat bev;
  for (size_t f = first; f < end; ++f) {
    const auto t_frame = std::chrono::steady_clock::now();
    PipelineFrame pf;
    auto t0 = std::chrono::steady_clock::now();
    bool labels_ok = true;
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const RigCamera& cam = rig.cameras[c];
      try {
        images[c] = dataset.rgb(cam.name, f);
      } catch (const InputError&) {
        // A camera that fails is black for this frame; the tracker goes on with the others.
        images[c] = cv::Mat(cam.model->height(), cam.model->width(), CV_8UC3, cv::Scalar(0, 0, 0));
        ++pf.missing_images;
      }
      labels[c] = dataset.label(cam.name, f);
      labels_ok = labels_ok && !labels[c].empty();
    }
    view.render(images, &bev);
    pf.t_surround_ms = msSince(t0);

    FrameMeasurement m;
    m.timestamp = dataset.timestamp(f);
    if (labels_ok) {
      t0 = std::chrono::steady_clock::now();
      SegmentationInput in;
      in.frame = f;
      in.surround_view = bev;
      in.labels = labels;
      const cv::Mat mask = segmenter.segment(in);
      pf.t_segment_ms = msSince(t0);
      const cv::Mat exact = dataset.freeSpace(f);
      if (!exact.empty()) pf.segmentation_iou = freeSpaceIoU(mask, exact);
      t0 = std::chrono::steady_clock::now();
      m.scan = lidar.scan(mask, m.timestamp);
      m.has_scan = m.scan.validCount() > 0;
      pf.t_lidar_ms = msSince(t0);
      t0 = std::chrono::steady_clock::now();
      m.features = extractor.extract(bev, mask);
      m.has_features = !m.features.features.empty();
      pf.t_features_ms = msSince(t0);
    }
    const SE2 T = tracker.process(m, &pf.tracker);
    (void)T;
    pf.t_total_ms = msSince(t_frame);
    run.frames.push_back(pf);
    if (progress) progress(f - first + 1, end - first);
  }
  for (const auto& [t, T] : tracker.trajectory()) run.trajectory.push_back({t, toIsometry(T)});
  for (const auto& [t, T] : tracker.keyframes()) run.keyframes.push_back({t, toIsometry(T)});
  return run;
}

void writeOdometryRun(const std::string& dir, const OdometryRun& run) {
  std::filesystem::create_directories(dir);
  writeTum(dir + "/trajectory.tum", run.trajectory);
  writeTum(dir + "/keyframes.tum", run.keyframes);
  std::string csv =
      "frame,timestamp,features,feature_matches,feature_inliers,scan_points,scan_correspondences,"
      "scan_inliers,fallback,keyframe,local_ba,missing_images,segmentation_iou,t_surround_ms,"
      "t_segment_ms,t_lidar_ms,t_features_ms,t_match_ms,t_scan_ms,t_ransac_ms,t_solve_ms,t_ba_ms,"
      "t_total_ms\n";
  char line[512];
  for (const PipelineFrame& p : run.frames) {
    const FrameDiagnostics& d = p.tracker;
    std::snprintf(line, sizeof line,
                  "%zu,%.6f,%d,%d,%d,%d,%d,%d,%s,%d,%d,%d,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                  "%.3f,%.3f,%.3f\n",
                  d.frame, d.timestamp, d.features, d.feature_matches, d.feature_inliers,
                  d.scan_points, d.scan_correspondences, d.scan_inliers, fallbackName(d.fallback),
                  d.keyframe ? 1 : 0, d.local_ba ? 1 : 0, p.missing_images, p.segmentation_iou,
                  p.t_surround_ms, p.t_segment_ms, p.t_lidar_ms, p.t_features_ms, d.t_match_ms,
                  d.t_scan_ms, d.t_ransac_ms, d.t_solve_ms, d.t_ba_ms, p.t_total_ms);
    csv += line;
  }
  writeFileAtomic(dir + "/diagnostics.csv", csv);
}

}  // namespace vilivo
