// The ViLiVO pose tracker: the right half of the paper's Fig. 2.
//
// Per frame: predict the motion from the keyframe (the previous estimate composed with the
// Ackermann odometry since the previous frame); match ground features directly and scans by
// PL-ICP against the keyframe; reject outliers with RANSAC; solve the relative pose with Ceres
// (equation 1); replace it by the odometry where the two differ by more than 0.2 m or 0.1 rad;
// when the keyframe rule fires, refine the poses since the keyframe and its feature points by
// local bundle adjustment (equation 4) and make the current frame the new keyframe.
//
// Modes: `scan` (scan matching only), `feature` (features only), `fused` (both, weighted
// w1 = 1.0 for features and w2 = 0.1 for scan points).
#pragma once

#include <string>
#include <vector>

#include "vilivo/backend/direct_matcher.h"
#include "vilivo/backend/keyframe_selector.h"
#include "vilivo/backend/local_bundle_adjustment.h"
#include "vilivo/backend/motion_prediction.h"
#include "vilivo/backend/pose_solver.h"
#include "vilivo/backend/ransac.h"
#include "vilivo/backend/scan_matcher.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/laser_scan.h"

namespace vilivo {

enum class TrackerMode { kScan, kFeature, kFused };
// "scan", "feature", "fused"; throws InputError for another name.
TrackerMode trackerModeFromName(const std::string& name);
const char* trackerModeName(TrackerMode mode);

struct TrackerParams {
  TrackerMode mode = TrackerMode::kFused;
  bool use_ransac = true;
  bool use_local_ba = true;
  bool use_odometry_check = true;
  double odometry_check_translation = 0.2;  // m
  double odometry_check_rotation = 0.1;     // rad
  int min_feature_inliers = 12;  // fewer: the features do not count for this frame
  int min_scan_inliers = 40;     // fewer: the scan does not count
  DirectMatcherParams direct;
  ScanMatcherParams scan;
  RansacParams feature_ransac{0.08, 300, 0.999, 1};
  RansacParams scan_ransac{0.15, 300, 0.999, 2};
  PoseSolverParams solver;
  KeyframeParams keyframes;
};

// One frame's measurements from the front end. A missing camera image or failed segmentation is
// a frame without features or scan (empty, or has_* false).
struct FrameMeasurement {
  double timestamp = 0.0;
  bool has_scan = false;
  LaserScan scan;
  bool has_features = false;
  GroundFeatures features;
};

enum class Fallback { kNone, kTooFewMeasurements, kOdometryCheck, kSolveFailed };
const char* fallbackName(Fallback f);

struct FrameDiagnostics {
  size_t frame = 0;
  double timestamp = 0.0;
  int features = 0;
  int feature_matches = 0;
  int feature_inliers = 0;
  int scan_points = 0;
  int scan_correspondences = 0;
  int scan_inliers = 0;
  Fallback fallback = Fallback::kNone;
  bool keyframe = false;  // this frame became a keyframe
  bool local_ba = false;  // a local BA ran at this frame
  // Stage times, milliseconds.
  double t_match_ms = 0.0, t_scan_ms = 0.0, t_ransac_ms = 0.0, t_solve_ms = 0.0, t_ba_ms = 0.0;
};

class PoseTracker final {
 public:
  // odometry: the CAN model; T_W_B0: the pose of the first frame.
  PoseTracker(const MotionPrediction& odometry, const TrackerParams& params, const SE2& T_W_B0);

  // Tracks one frame; frames come in time order. Returns the frame's pose T_W_B as tracked now
  // (trajectory() has the values after local BA).
  SE2 process(const FrameMeasurement& m, FrameDiagnostics* diagnostics = nullptr);

  // The pose of every frame so far, refined by local BA where it ran; and the keyframes.
  std::vector<std::pair<double, SE2>> trajectory() const;
  const std::vector<std::pair<double, SE2>>& keyframes() const { return keyframes_; }

 private:
  struct WindowFrame {
    size_t index = 0;  // into poses_
    SE2 T_kf_frame;
    std::vector<BaObservation> features;
    std::vector<ScanLineMatch> scan;
  };

  void closeKeyframe(size_t frame, const FrameMeasurement& m, FrameDiagnostics* d);

  const MotionPrediction& odometry_;
  TrackerParams params_;
  DirectMatcher direct_;
  ScanMatcher scan_matcher_;
  KeyframeSelector selector_;

  bool started_ = false;
  // The current keyframe.
  SE2 T_W_kf_;
  double t_kf_ = 0.0;
  FrameMeasurement kf_;
  std::vector<WindowFrame> window_;
  // The previous frame.
  double t_prev_ = 0.0;
  SE2 T_kf_prev_;
  // Results: per frame (keyframe index, pose in the keyframe), resolved to the world on output.
  std::vector<std::pair<double, SE2>> poses_;  // world poses
  std::vector<std::pair<double, SE2>> keyframes_;
};

}  // namespace vilivo
