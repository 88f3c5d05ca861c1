// The ViLiVO pose tracker: the right half of the paper's Fig. 2.
//
// Per frame: predict the motion from the keyframe (the previous estimate composed with the
// Ackermann odometry since the previous frame); match ground features directly and scans by
// PL-ICP against the keyframe; reject outliers with RANSAC; solve the relative pose with Ceres
// (equation 1); replace it by the odometry since the keyframe where the two disagree (the
// odometry check); when the keyframe rule fires, refine the poses since the keyframe and its
// feature points by local bundle adjustment (equation 4) and make the current frame the new
// keyframe.
//
// Modes: `scan` (scan matching only), `feature` (features only), `fused` (both).
//
// How the fusion weighs its two blocks (FusionParams::weighting):
//  - kPaper: the paper's fixed weights, w1 = 1.0 for features and w2 = 0.1 for scan points, every
//    block that has enough inliers used, the paper's fixed odometry check (0.2 m, 0.1 rad);
//  - kInformation (the default): each block's weight from its measured information
//    (block_estimate.h: its residual spread and geometry, the scan's inflated for correlated
//    segmentation errors), so that in equation (1) and in the local BA a block counts as much
//    as it knows; a consistency gate that drops, for one frame, the block that disagrees with the
//    other beyond their covariances and is the farther from the odometry; and an odometry check
//    whose threshold follows the CAN noise model over the keyframe interval (odometry_check.h).
// docs/odometry.md ("Fusion") gives the measurements behind both.
#pragma once

#include <string>
#include <vector>

#include "vilivo/backend/direct_matcher.h"
#include "vilivo/backend/keyframe_selector.h"
#include "vilivo/backend/local_bundle_adjustment.h"
#include "vilivo/backend/motion_prediction.h"
#include "vilivo/backend/odometry_check.h"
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

enum class FusionWeighting { kPaper, kInformation };
// "paper", "information"; throws InputError for another name.
FusionWeighting fusionWeightingFromName(const std::string& name);
const char* fusionWeightingName(FusionWeighting w);

struct FusionParams {
  FusionWeighting weighting = FusionWeighting::kInformation;
  // kInformation only: the consistency gate between the feature and the scan block.
  bool consistency_gate = true;
  double gate_chi2 = 11.34;  // chi-square, 3 degrees of freedom, 1 % false alarms
  // Least point noise assumed (m): a feature's bird's-eye position, a scan point's distance to its
  // line.
  double feature_sigma_floor = 0.005;
  double scan_sigma_floor = 0.01;
  // Covariance inflation for errors correlated from point to point (block_estimate.h), measured
  // against the exact poses of rendered sequences (docs/odometry.md, "Fusion").
  double feature_inflation = 1.0;
  double scan_inflation = 300.0;
  // The share of the scan's weight that its residuals keep in the local BA of the fused mode,
  // where every frame of the window is pulled against the same keyframe scan (its error is common
  // to all of them) while each feature point has one observation. 0.3 measured with the fitted
  // segmentation noise (docs/odometry.md, "Fusion"); scan-only keeps the whole weight.
  double ba_scan_weight_scale = 0.3;
  // kInformation only: the odometry since the keyframe as a prior in equation (1), with the CAN
  // noise model's covariance.
  bool odometry_prior = true;
  // kInformation only: the odometry check from the CAN noise model, chi-square, 3 degrees of freedom.
  OdometryNoiseModel odometry_noise;
  double odometry_check_chi2 = 16.27;  // 0.1 % false alarms
};

struct TrackerParams {
  TrackerMode mode = TrackerMode::kFused;
  bool use_ransac = true;
  bool use_local_ba = true;
  bool use_odometry_check = true;
  double odometry_check_translation = 0.2;  // m, FusionWeighting::kPaper
  double odometry_check_rotation = 0.1;     // rad, FusionWeighting::kPaper
  int min_feature_inliers = 12;  // fewer: the features do not count for this frame
  int min_scan_inliers = 40;     // fewer: the scan does not count
  DirectMatcherParams direct;
  ScanMatcherParams scan;
  RansacParams feature_ransac{0.08, 300, 0.999, 1};
  RansacParams scan_ransac{0.15, 300, 0.999, 2};
  PoseSolverParams solver;
  KeyframeParams keyframes;
  FusionParams fusion;
};

// One frame's measurements from the front end. A missing camera image or failed segmentation is
// a frame without features or scan (empty, or has_* false).
struct FrameMeasurement {
  double timestamp = 0.0;
  bool has_scan = false;
  LaserScan scan;
  bool has_features = false;
  GroundFeatures features;
  // Every camera delivered an image of this instant. A frame with a dead camera sees only part of
  // the ground; it does not become a keyframe (every later frame is matched against it) while the
  // keyframe rule's limits are exceeded by less than KeyframeParams::incomplete_slack.
  bool complete = true;
};

enum class Fallback { kNone, kTooFewMeasurements, kOdometryCheck, kSolveFailed };
const char* fallbackName(Fallback f);

// The consistency gate's verdict for a frame.
enum class Gate { kNone, kScanDropped, kFeaturesDropped };
const char* gateName(Gate g);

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
  // The blocks (kInformation): point noise (m), the scan's weight relative to the features', the
  // gate's chi-square between the blocks and its verdict, the odometry check's chi-square.
  double feature_sigma = 0.0, scan_sigma = 0.0, w_scan = 0.0;
  double gate_chi2 = 0.0;
  Gate gate = Gate::kNone;
  double odometry_chi2 = 0.0;
  // The frame in its keyframe (frame kf_frame) as each block alone gives it, as the odometry does,
  // and as tracked (before local BA): x, y (m), theta (rad). NaN where a block is missing.
  size_t kf_frame = 0;
  SE2 T_kf_features, T_kf_scan, T_kf_odometry, T_kf_frame;
  bool has_feature_block = false, has_scan_block = false;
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
    double scan_weight = 0.0;  // of each scan residual, relative to a feature's
    bool has_prior = false;    // the odometry prior of its solve
    PosePrior prior;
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
  size_t kf_frame_ = 0;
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
