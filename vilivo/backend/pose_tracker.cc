#include "vilivo/backend/pose_tracker.h"

#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "vilivo/backend/block_estimate.h"
#include "vilivo/backend/local_bundle_adjustment.h"
#include "vilivo/core/error.h"

namespace vilivo {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TrackerMode trackerModeFromName(const std::string& name) {
  if (name == "scan") return TrackerMode::kScan;
  if (name == "feature") return TrackerMode::kFeature;
  if (name == "fused") return TrackerMode::kFused;
  throw InputError("", "--mode", "scan, feature or fused", "'" + name + "'");
}

const char* trackerModeName(TrackerMode mode) {
  switch (mode) {
    case TrackerMode::kScan:
      return "scan";
    case TrackerMode::kFeature:
      return "feature";
    case TrackerMode::kFused:
    default:
      return "fused";
  }
}

FusionWeighting fusionWeightingFromName(const std::string& name) {
  if (name == "paper") return FusionWeighting::kPaper;
  if (name == "information") return FusionWeighting::kInformation;
  throw InputError("", "--fusion", "paper or information", "'" + name + "'");
}

const char* fusionWeightingName(FusionWeighting w) {
  return w == FusionWeighting::kPaper ? "paper" : "information";
}

const char* gateName(Gate g) {
  switch (g) {
    case Gate::kScanDropped:
      return "scan_dropped";
    case Gate::kFeaturesDropped:
      return "features_dropped";
    case Gate::kNone:
    default:
      return "none";
  }
}

const char* fallbackName(Fallback f) {
  switch (f) {
    case Fallback::kTooFewMeasurements:
      return "too_few_measurements";
    case Fallback::kOdometryCheck:
      return "odometry_check";
    case Fallback::kSolveFailed:
      return "solve_failed";
    case Fallback::kNone:
    default:
      return "none";
  }
}

PoseTracker::PoseTracker(const MotionPrediction& odometry, const TrackerParams& params,
                         const SE2& T_W_B0)
    : odometry_(odometry),
      params_(params),
      direct_(params.direct),
      scan_matcher_(params.scan),
      selector_(params.keyframes),
      T_W_kf_(T_W_B0) {}

SE2 PoseTracker::process(const FrameMeasurement& m, FrameDiagnostics* diag) {
  FrameDiagnostics local;
  FrameDiagnostics& d = diag ? *diag : local;
  d = FrameDiagnostics{};
  d.frame = poses_.size();
  d.timestamp = m.timestamp;
  d.features = m.has_features ? static_cast<int>(m.features.features.size()) : 0;
  d.scan_points = m.has_scan ? static_cast<int>(m.scan.validCount()) : 0;
  if (!started_) {
    started_ = true;
    t_kf_ = t_prev_ = m.timestamp;
    kf_ = m;
    T_kf_prev_ = SE2();
    poses_.push_back({m.timestamp, T_W_kf_});
    keyframes_.push_back({m.timestamp, T_W_kf_});
    d.keyframe = true;
    return T_W_kf_;
  }
  const TrackerParams& P = params_;
  const SE2 predicted = T_kf_prev_ * odometry_.relative(t_prev_, m.timestamp);
  const SE2 odometry_kf = odometry_.relative(t_kf_, m.timestamp);

  // Features: direct matching around the prediction, then RANSAC.
  std::vector<FeatureMatch> features;
  std::vector<BaObservation> observations;
  const bool try_features = P.mode != TrackerMode::kScan && m.has_features && kf_.has_features;
  if (try_features) {
    auto t0 = std::chrono::steady_clock::now();
    const std::vector<FeatureCorrespondence> matches =
        direct_.match(kf_.features, m.features, predicted);
    d.t_match_ms = msSince(t0);
    d.feature_matches = static_cast<int>(matches.size());
    std::vector<Eigen::Vector2d> a, b;
    for (const auto& c : matches) {
      a.push_back(kf_.features.features[c.kf].p_B);
      b.push_back(m.features.features[c.cur].p_B);
    }
    std::vector<int> inliers;
    t0 = std::chrono::steady_clock::now();
    if (P.use_ransac) {
      inliers = ransacRigid2d(a, b, P.feature_ransac, d.frame).inliers;
    } else {
      for (size_t i = 0; i < a.size(); ++i) inliers.push_back(static_cast<int>(i));
    }
    d.t_ransac_ms += msSince(t0);
    for (int i : inliers) {
      features.push_back({a[i], b[i]});
      observations.push_back({matches[i].kf, b[i]});
    }
    d.feature_inliers = static_cast<int>(inliers.size());
  }
  const bool features_ok = d.feature_inliers >= P.min_feature_inliers;

  // Scan: PL-ICP from the prediction, then RANSAC on the point pairs it found.
  std::vector<ScanLineMatch> scan;
  SE2 scan_estimate = predicted;
  const bool try_scan = P.mode != TrackerMode::kFeature && m.has_scan && kf_.has_scan;
  if (try_scan) {
    auto t0 = std::chrono::steady_clock::now();
    const ScanMatchResult sm = scan_matcher_.match(kf_.scan, m.scan, predicted);
    d.t_scan_ms = msSince(t0);
    if (sm.valid) {
      scan_estimate = sm.T_ref_sens;
      d.scan_correspondences = static_cast<int>(sm.correspondences.size());
      const std::vector<ScanLineMatch>& lines = sm.lines;
      std::vector<Eigen::Vector2d> a, b;
      for (const ScanLineMatch& l : lines) {
        // The pair for RANSAC: the point and its foot on the reference line.
        const Eigen::Vector2d pk = sm.T_ref_sens * l.p_cur;
        a.push_back(pk - l.n_kf.dot(pk - l.q_kf) * l.n_kf);
        b.push_back(l.p_cur);
      }
      std::vector<int> inliers;
      t0 = std::chrono::steady_clock::now();
      if (P.use_ransac) {
        inliers = ransacRigid2d(a, b, P.scan_ransac, d.frame).inliers;
      } else {
        for (size_t i = 0; i < a.size(); ++i) inliers.push_back(static_cast<int>(i));
      }
      d.t_ransac_ms += msSince(t0);
      for (int i : inliers) scan.push_back(lines[i]);
      d.scan_inliers = static_cast<int>(inliers.size());
    }
  }
  const bool scan_ok = d.scan_inliers >= P.min_scan_inliers;

  // Each block on its own: its pose and covariance.
  const FusionParams& F = P.fusion;
  const bool information = F.weighting == FusionWeighting::kInformation;
  bool use_f = features_ok && P.mode != TrackerMode::kScan;
  bool use_s = scan_ok && P.mode != TrackerMode::kFeature;
  BlockEstimate fb, sb;
  if (use_f) fb = featureBlock(features, F.feature_sigma_floor, F.feature_inflation);
  if (use_s) sb = scanBlock(scan, scan_estimate, F.scan_sigma_floor, F.scan_inflation);
  d.kf_frame = kf_frame_;
  d.T_kf_odometry = odometry_kf;
  d.has_feature_block = fb.valid;
  d.has_scan_block = sb.valid;
  if (fb.valid) {
    d.T_kf_features = fb.T_kf_frame;
    d.feature_sigma = fb.point_sigma;
  }
  if (sb.valid) {
    d.T_kf_scan = sb.T_kf_frame;
    d.scan_sigma = sb.point_sigma;
  }
  Eigen::Matrix3d odometry_cov = Eigen::Matrix3d::Zero();
  if (information) {
    // A block whose geometry fixes no pose does not count.
    use_f = use_f && fb.valid;
    use_s = use_s && sb.valid;
    odometry_cov = odometryCovariance(odometry_kf, odometry_.wheelbase(), F.odometry_noise);
    // The consistency gate: the two blocks disagree beyond their covariances, so one is wrong for
    // this frame; the one farther from the odometry goes.
    if (F.consistency_gate && use_f && use_s) {
      d.gate_chi2 = mahalanobis2(sb.T_kf_frame, fb.T_kf_frame, sb.covariance + fb.covariance);
      if (d.gate_chi2 > F.gate_chi2) {
        const double chi_f = mahalanobis2(fb.T_kf_frame, odometry_kf, fb.covariance + odometry_cov);
        const double chi_s = mahalanobis2(sb.T_kf_frame, odometry_kf, sb.covariance + odometry_cov);
        if (chi_s >= chi_f) {
          use_s = false;
          d.gate = Gate::kScanDropped;
        } else {
          use_f = false;
          d.gate = Gate::kFeaturesDropped;
        }
      }
    }
  }

  // The odometry check (kInformation), on each block before the solve: a block farther from the
  // odometry than the odometry itself can be off over this interval is not trusted for this frame.
  // The threshold is the odometry's, whatever the block claims for itself (a block that knows it is
  // vague must not widen the check that catches it), and it is applied before the odometry joins
  // the solve as a prior, which would pull a wrong block within reach of the check.
  bool failed_check = false;
  if (information && P.use_odometry_check && (use_f || use_s)) {
    const double chi_f = use_f ? mahalanobis2(fb.T_kf_frame, odometry_kf, odometry_cov) : 0.0;
    const double chi_s = use_s ? mahalanobis2(sb.T_kf_frame, odometry_kf, odometry_cov) : 0.0;
    d.odometry_chi2 = std::max(chi_f, chi_s);
    if (chi_f > F.odometry_check_chi2) use_f = false;
    if (chi_s > F.odometry_check_chi2) use_s = false;
    failed_check = !use_f && !use_s;
  }

  // The relative pose, equation (1), over the blocks kept.
  const bool measurements_ok = use_f || use_s;
  PoseSolverParams sp = P.solver;
  PosePrior prior;
  const bool use_prior = information && F.odometry_prior && measurements_ok;
  if (information && measurements_ok) {
    // Weights in proportion to each residual's information, in units of the first block's
    // residual variance (kept at w1).
    const double var_f = fb.point_sigma * fb.point_sigma * F.feature_inflation;
    const double var_s = sb.point_sigma * sb.point_sigma * F.scan_inflation;
    const double var_ref = use_f ? var_f : var_s;
    if (use_s) sp.w_scan = sp.w_feature * var_ref / var_s;
    if (use_prior) {
      prior.T = odometry_kf;
      const Eigen::LLT<Eigen::Matrix3d> llt(odometry_cov.inverse());
      prior.sqrt_information = std::sqrt(sp.w_feature * var_ref) * Eigen::Matrix3d(llt.matrixU());
    }
  }
  d.w_scan = use_s ? sp.w_scan : 0.0;
  // Every fallback takes the odometry since the keyframe, not the last frame's estimate composed
  // with the odometry's step: an error that the last frame let through is not inherited.
  SE2 T = odometry_kf;
  if (!measurements_ok) {
    d.fallback = failed_check ? Fallback::kOdometryCheck : Fallback::kTooFewMeasurements;
  } else {
    SE2 x = use_s ? scan_estimate : predicted;
    const auto t0 = std::chrono::steady_clock::now();
    if (!solveRelativePose(use_f ? features : std::vector<FeatureMatch>{},
                           use_s ? scan : std::vector<ScanLineMatch>{}, sp, &x, nullptr,
                           use_prior ? &prior : nullptr)) {
      d.fallback = Fallback::kSolveFailed;
    } else {
      T = x;
    }
    d.t_solve_ms = msSince(t0);
  }
  // The paper's odometry check, on the solution: a step that differs from the odometry by more
  // than fixed thresholds is not trusted.
  if (!information && P.use_odometry_check && d.fallback == Fallback::kNone) {
    const SE2 diff = odometry_kf.inverse() * T;
    if (diff.translation().norm() > P.odometry_check_translation ||
        std::abs(diff.theta()) > P.odometry_check_rotation) {
      T = odometry_kf;
      d.fallback = Fallback::kOdometryCheck;
    }
  }
  d.T_kf_frame = T;

  WindowFrame w;
  w.index = poses_.size();
  w.T_kf_frame = T;
  if (d.fallback == Fallback::kNone) {
    if (use_f) w.features = std::move(observations);
    if (use_s) {
      w.scan = std::move(scan);
      // The scale weighs the scans against the features in the BA; alone they keep their weight.
      const double scale = P.mode == TrackerMode::kFused ? F.ba_scan_weight_scale : 1.0;
      w.scan_weight = information ? sp.w_scan * scale : P.solver.w_scan;
    }
    w.has_prior = use_prior;
    w.prior = prior;
  }
  window_.push_back(std::move(w));
  poses_.push_back({m.timestamp, T_W_kf_ * T});

  if (selector_.needNewKeyframe(T, odometry_kf, m.timestamp - t_kf_, measurements_ok, m.complete)) {
    closeKeyframe(poses_.size() - 1, m, &d);
  } else {
    T_kf_prev_ = T;
    t_prev_ = m.timestamp;
  }
  return poses_.back().second;
}

void PoseTracker::closeKeyframe(size_t frame, const FrameMeasurement& m, FrameDiagnostics* d) {
  if (params_.use_local_ba && !window_.empty()) {
    LocalBaProblem problem;
    if (kf_.has_features)
      for (const GroundFeature& f : kf_.features.features) problem.points.push_back(f.p_B);
    // The frames' odometry priors share one error (the scale error and the steering bias act on
    // every frame of the window alike), so together they carry about one frame's information about
    // where the window lies: each keeps 1 / (frames) of its own.
    const double prior_scale = 1.0 / std::sqrt(static_cast<double>(window_.size()));
    for (const WindowFrame& w : window_) {
      PosePrior prior = w.prior;
      prior.sqrt_information *= prior_scale;
      problem.frames.push_back({w.T_kf_frame, w.features, w.scan, w.scan_weight, w.has_prior, prior});
    }
    const auto t0 = std::chrono::steady_clock::now();
    const LocalBaSummary s = solveLocalBundleAdjustment(&problem, params_.solver);
    d->t_ba_ms = msSince(t0);
    if (s.usable && s.residuals > 0) {
      d->local_ba = true;
      for (size_t k = 0; k < window_.size(); ++k) {
        window_[k].T_kf_frame = problem.frames[k].T_kf_frame;
        poses_[window_[k].index].second = T_W_kf_ * window_[k].T_kf_frame;
      }
    }
  }
  T_W_kf_ = poses_[frame].second;
  kf_frame_ = frame;
  t_kf_ = t_prev_ = m.timestamp;
  kf_ = m;
  T_kf_prev_ = SE2();
  window_.clear();
  keyframes_.push_back({m.timestamp, T_W_kf_});
  d->keyframe = true;
}

std::vector<std::pair<double, SE2>> PoseTracker::trajectory() const { return poses_; }

}  // namespace vilivo
