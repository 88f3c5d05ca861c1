#include "vilivo/pipeline/odometry_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "vilivo/backend/motion_prediction.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/frontend/free_space_segmenter.h"
#include "vilivo/frontend/segmenters.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Isometry3d toIsometry(const SE2& T) { return T.toIsometry(); }

// Two images of the same size and type with the same bytes (false when either is empty).
bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size() || a.type() != b.type()) return false;
  const size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}

// Every byte 0; stops at the first that is not (a live image's first row has one).
bool allZero(const cv::Mat& m) {
  const size_t row = m.cols * m.elemSize();
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* p = m.ptr<uint8_t>(y);
    if (std::any_of(p, p + row, [](uint8_t b) { return b != 0; })) return false;
  }
  return true;
}

// For each camera the bird's-eye pixels whose colour and label it gives (its tap of the largest
// weight): where a failed camera leaves the ground unobserved.
std::vector<cv::Mat> ownedRegions(const SurroundView& view) {
  std::vector<cv::Mat> owned;
  for (size_t c = 0; c < view.cameraCount(); ++c) owned.emplace_back(view.size(), view.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < view.size(); ++v)
    for (int u = 0; u < view.size(); ++u) {
      const std::vector<SurroundView::Tap> taps = view.taps(u, v);
      if (!taps.empty()) owned[static_cast<size_t>(taps.front().camera)].at<uint8_t>(v, u) = 255;
    }
  return owned;
}

}  // namespace

const std::vector<std::string>& odometryModeNames() {
  static const std::vector<std::string> names = {"scan", "feature", "fused", "odometry"};
  return names;
}

std::vector<OdometryRun> runOdometryModes(const FrameSource& source, const OdometryOptions& options,
                                          const std::vector<std::string>& modes,
                                          const std::function<void(size_t, size_t)>& progress) {
  const Rig& rig = source.rig();
  requireSurroundCameras(rig, source.where() + "/calibration/rig.yaml");
  checkSegmenterName(options.segmenter);
  if (modes.empty()) throw InputError("", "--modes", "at least one mode");
  for (const std::string& m : modes)
    if (std::find(odometryModeNames().begin(), odometryModeNames().end(), m) == odometryModeNames().end())
      throw InputError("", "--mode", "scan, feature, fused or odometry", "'" + m + "'");
  if (source.odometry().empty())
    throw InputError(source.where() + "/odometry.csv", "", "CAN samples", "none");
  const MotionPrediction odometry(source.odometry(), rig.vehicle.wheelbase);

  const size_t first = std::min(options.first_frame, source.frameCount());
  const size_t end = std::min(options.end_frame, source.frameCount());
  if (first >= end) throw InputError(source.where(), "frames", "at least one frame in the range");
  // The CAN must cover the frames: beyond its ends the motion prediction would hold the last
  // sample for ever, and the odometry would look fine while it is made up.
  {
    const std::vector<CanSample>& can = source.odometry();
    const double t0 = source.timestamp(first), t1 = source.timestamp(end - 1);
    if (t0 < can.front().timestamp - kCanCoverageSlack || t1 > can.back().timestamp + kCanCoverageSlack) {
      char found[160];
      std::snprintf(found, sizeof found, "CAN from %.3f to %.3f s, frames from %.3f to %.3f s",
                    can.front().timestamp, can.back().timestamp, t0, t1);
      throw InputError(source.where() + "/odometry.csv", "timestamp",
                       "CAN samples covering every frame (within 0.5 s of its ends)", found);
    }
  }
  SE2 T_W_B0;
  const Trajectory& gt = source.groundTruth();
  const double t_first = source.timestamp(first);
  if (!gt.empty()) {
    // The ground-truth pose closest in time to the first frame.
    const StampedPose* best = &gt.front();
    for (const StampedPose& p : gt)
      if (std::abs(p.timestamp - t_first) < std::abs(best->timestamp - t_first)) best = &p;
    T_W_B0 = SE2::fromIsometry(best->T_W_B);
  }

  // One tracker per VO mode; the odometry mode needs no front end.
  std::vector<OdometryRun> runs(modes.size());
  std::vector<std::unique_ptr<PoseTracker>> trackers(modes.size());
  bool any_tracker = false;
  for (size_t i = 0; i < modes.size(); ++i) {
    if (modes[i] == "odometry") continue;
    TrackerParams p = options.tracker;
    p.mode = trackerModeFromName(modes[i]);
    trackers[i] = std::make_unique<PoseTracker>(odometry, p, T_W_B0);
    any_tracker = true;
  }

  const SurroundView view(rig, options.surround_view);
  SegmenterOptions so;
  so.name = options.segmenter;
  so.noise = options.noise;
  so.onnx_model = options.onnx_model;
  const std::unique_ptr<FreeSpaceSegmenter> made = makeSegmenter(so, view);
  const FreeSpaceSegmenter& segmenter = *made;
  const VirtualLidar lidar(view.grid(), options.lidar);
  const GroundFeatureExtractor extractor(view.grid(), options.features);

  const std::array<bool, 256> free_classes = defaultFreeClasses();
  std::vector<cv::Mat> images(rig.cameras.size());
  std::vector<cv::Mat> last_good(rig.cameras.size());  // each camera's last live image
  std::vector<cv::Mat> owned;                           // made when a camera first fails
  cv::Mat bev;
  for (size_t f = first; f < end; ++f) {
    const double t = source.timestamp(f);
    for (size_t i = 0; i < modes.size(); ++i)
      if (!trackers[i]) runs[i].trajectory.push_back({t, toIsometry(T_W_B0 * odometry.relative(t_first, t))});
    if (!any_tracker) {
      if (progress) progress(f - first + 1, end - first);
      continue;
    }
    PipelineFrame pf;
    auto t0 = std::chrono::steady_clock::now();
    const SequenceFrame frame = source.frame(f);
    pf.t_read_ms = msSince(t0);
    const auto t_frame = std::chrono::steady_clock::now();
    t0 = t_frame;
    VILIVO_CHECK(frame.rgb.size() == rig.cameras.size() && frame.label.size() == rig.cameras.size());
    bool labels_ok = true;
    std::vector<size_t> dead;  // cameras without an image of this instant
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const RigCamera& cam = rig.cameras[c];
      const cv::Mat& rgb = frame.rgb[c];
      bool alive = !rgb.empty();
      if (!alive) {
        ++pf.missing_images;
      } else if (sameBytes(rgb, last_good[c])) {
        ++pf.frozen_images;
        alive = false;
      } else if (allZero(rgb)) {
        ++pf.black_images;
        alive = false;
      }
      if (alive) {
        images[c] = rgb;
        last_good[c] = rgb;
      } else {
        // A camera that fails is black for this frame and its ground unobserved; the tracker goes
        // on with the others.
        images[c] = cv::Mat(cam.model->height(), cam.model->width(), CV_8UC3, cv::Scalar(0, 0, 0));
        dead.push_back(c);
      }
      labels_ok = labels_ok && !frame.label[c].empty();
    }
    // Where the segmenter reads labels, they are carried into the view in the same pass.
    cv::Mat labels_in_view;
    if (labels_ok && segmenter.needsLabels())
      view.render(images, frame.label, free_classes, &bev, &labels_in_view);
    else
      view.render(images, &bev);
    pf.t_surround_ms = msSince(t0);

    FrameMeasurement m;
    m.timestamp = t;
    m.complete = dead.empty();
    cv::Mat mask;
    if (labels_ok || !segmenter.needsLabels()) {
      t0 = std::chrono::steady_clock::now();
      SegmentationInput in;
      in.frame = f;
      in.surround_view = bev;
      in.labels = frame.label;
      in.labels_in_view = labels_in_view;
      in.labels_in_view_classes = free_classes;
      mask = segmenter.segment(in);
      // What a dead camera would have seen is unknown, not free and not an obstacle: no scan point
      // and no feature comes from it.
      for (size_t c : dead) {
        if (owned.empty()) owned = ownedRegions(view);
        mask.setTo(cv::Scalar(kMaskUnobserved), owned[c]);
      }
      pf.t_segment_ms = msSince(t0);
      t0 = std::chrono::steady_clock::now();
      m.scan = lidar.scan(mask, m.timestamp);
      m.has_scan = m.scan.validCount() > 0;
      pf.t_lidar_ms = msSince(t0);
      t0 = std::chrono::steady_clock::now();
      m.features = extractor.extract(bev, mask);
      m.has_features = !m.features.features.empty();
      pf.t_features_ms = msSince(t0);
    }
    const double t_front_ms = msSince(t_frame);
    // Scoring, outside the timings: the mask against the exact free space, and against the labels
    // carried into the view (what a perfect segmenter would output), where the dataset has them.
    if (!mask.empty() && !frame.free_space.empty()) pf.segmentation_iou = freeSpaceIoU(mask, frame.free_space);
    if (!mask.empty() && labels_ok)
      pf.segmentation_iou_labels = freeSpaceIoU(
          mask, labels_in_view.empty() ? view.labelsToMask(frame.label, free_classes) : labels_in_view);
    for (size_t i = 0; i < modes.size(); ++i) {
      if (!trackers[i]) continue;
      const auto t_track = std::chrono::steady_clock::now();
      PipelineFrame p = pf;
      trackers[i]->process(m, &p.tracker);
      p.t_total_ms = t_front_ms + msSince(t_track);
      runs[i].frames.push_back(p);
    }
    if (progress) progress(f - first + 1, end - first);
  }
  for (size_t i = 0; i < modes.size(); ++i) {
    if (!trackers[i]) continue;
    for (const auto& [t, T] : trackers[i]->trajectory()) runs[i].trajectory.push_back({t, toIsometry(T)});
    for (const auto& [t, T] : trackers[i]->keyframes()) runs[i].keyframes.push_back({t, toIsometry(T)});
  }
  return runs;
}

OdometryRun runOdometry(const FrameSource& source, const OdometryOptions& options,
                        const std::function<void(size_t, size_t)>& progress) {
  return std::move(runOdometryModes(source, options, {trackerModeName(options.tracker.mode)}, progress).front());
}

void writeOdometryRun(const std::string& dir, const OdometryRun& run) {
  std::filesystem::create_directories(dir);
  writeTum(dir + "/trajectory.tum", run.trajectory);
  writeTum(dir + "/keyframes.tum", run.keyframes);
  std::string csv =
      "frame,timestamp,features,feature_matches,feature_inliers,scan_points,scan_correspondences,"
      "scan_inliers,fallback,keyframe,local_ba,missing_images,segmentation_iou,t_read_ms,t_surround_ms,"
      "t_segment_ms,t_lidar_ms,t_features_ms,t_match_ms,t_scan_ms,t_ransac_ms,t_solve_ms,t_ba_ms,"
      "t_total_ms,feature_sigma,scan_sigma,w_scan,gate_chi2,gate,odometry_chi2,kf_frame,feature_x,"
      "feature_y,feature_theta,scan_x,scan_y,scan_theta,odometry_x,odometry_y,odometry_theta,pose_x,"
      "pose_y,pose_theta,frozen_images,black_images\n";
  char line[1024];
  const auto pose = [](bool has, const SE2& T) {
    char b[96];
    if (has)
      std::snprintf(b, sizeof b, "%.6f,%.6f,%.7f", T.x(), T.y(), T.theta());
    else
      std::snprintf(b, sizeof b, "nan,nan,nan");
    return std::string(b);
  };
  for (const PipelineFrame& p : run.frames) {
    const FrameDiagnostics& d = p.tracker;
    std::snprintf(line, sizeof line,
                  "%zu,%.6f,%d,%d,%d,%d,%d,%d,%s,%d,%d,%d,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                  "%.3f,%.3f,%.3f,%.5f,%.5f,%.6g,%.4g,%s,%.4g,%zu,%s,%s,%s,%s,%d,%d\n",
                  d.frame, d.timestamp, d.features, d.feature_matches, d.feature_inliers,
                  d.scan_points, d.scan_correspondences, d.scan_inliers, fallbackName(d.fallback),
                  d.keyframe ? 1 : 0, d.local_ba ? 1 : 0, p.missing_images, p.segmentation_iou,
                  p.t_read_ms, p.t_surround_ms, p.t_segment_ms, p.t_lidar_ms, p.t_features_ms, d.t_match_ms,
                  d.t_scan_ms, d.t_ransac_ms, d.t_solve_ms, d.t_ba_ms, p.t_total_ms, d.feature_sigma,
                  d.scan_sigma, d.w_scan, d.gate_chi2, gateName(d.gate), d.odometry_chi2, d.kf_frame,
                  pose(d.has_feature_block, d.T_kf_features).c_str(),
                  pose(d.has_scan_block, d.T_kf_scan).c_str(), pose(d.frame > 0, d.T_kf_odometry).c_str(),
                  pose(d.frame > 0, d.T_kf_frame).c_str(), p.frozen_images, p.black_images);
    csv += line;
  }
  writeFileAtomic(dir + "/diagnostics.csv", csv);
}

}  // namespace vilivo
