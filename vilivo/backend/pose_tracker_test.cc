#include "vilivo/backend/pose_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vilivo/backend/synthetic_scan.h"
#include "vilivo/core/counter_rng.h"
#include "vilivo/core/error.h"

namespace vilivo {
namespace {

// A drive through the synthetic room of synthetic_scan.h: an arc at 1 m/s for 6 s, frames at
// 25 Hz, CAN at 30 Hz with a 3 % wheel-speed scale error and a steering bias, so that the odometry
// alone drifts; ground features are fixed random points with random ORB-like descriptors.
struct Drive {
  std::vector<double> t;
  std::vector<SE2> T_W_B;
  std::vector<CanSample> can;
  std::vector<Eigen::Vector2d> landmarks;
  cv::Mat descriptors;  // one row per landmark
};

constexpr double kWheelbase = 2.85;

SE2 truePose(double t) {
  const double v = 1.0, steer = 0.06;
  return SE2(-2.0, 1.0, 0.0) * SE2::exp({v * t, 0.0, std::tan(steer) / kWheelbase * v * t});
}

Drive makeDrive(double seconds = 6.0) {
  Drive d;
  for (int i = 0; i <= static_cast<int>(seconds * 25); ++i) {
    d.t.push_back(i / 25.0);
    d.T_W_B.push_back(truePose(i / 25.0));
  }
  for (int i = 0; i <= static_cast<int>(seconds * 30) + 1; ++i) {
    const double t = i / 30.0;
    d.can.push_back({t, 1.0 * 1.03, 0.06 + 0.004, 0.0});
  }
  d.descriptors = cv::Mat(400, 32, CV_8U);
  for (int i = 0; i < 400; ++i) {
    CounterRng r(5, RandomStream::kSceneGeneration, 0, 0, i);
    d.landmarks.emplace_back(-5.5 + 13.0 * r.uniform(), -3.5 + 9.0 * r.uniform());
    for (int b = 0; b < 32; ++b) d.descriptors.at<uint8_t>(i, b) = static_cast<uint8_t>(r.next());
  }
  return d;
}

FrameMeasurement measure(const Drive& d, size_t k, bool features, bool scan) {
  FrameMeasurement m;
  m.timestamp = d.t[k];
  const SE2 T_B_W = d.T_W_B[k].inverse();
  if (scan) {
    m.scan = testing::roomScan(d.T_W_B[k], 0.01, k);
    m.has_scan = true;
  }
  if (features) {
    std::vector<int> rows;
    for (size_t i = 0; i < d.landmarks.size(); ++i) {
      const Eigen::Vector2d p = T_B_W * d.landmarks[i];
      if (p.norm() > 7.0) continue;
      CounterRng r(9, RandomStream::kSegmentationNoise, k, 0, i);
      GroundFeature f;
      f.p_B = p + Eigen::Vector2d(0.01 * r.normal(), 0.01 * r.normal());  // a quarter pixel
      m.features.features.push_back(f);
      rows.push_back(static_cast<int>(i));
    }
    m.features.descriptors = cv::Mat(static_cast<int>(rows.size()), 32, CV_8U);
    for (size_t j = 0; j < rows.size(); ++j) d.descriptors.row(rows[j]).copyTo(m.features.descriptors.row(static_cast<int>(j)));
    m.has_features = !rows.empty();
  }
  return m;
}

struct Outcome {
  double final_error = 0.0;
  double odometry_error = 0.0;
  int fallbacks = 0;
  int keyframes = 0;
  std::string fallback_log;  // "frame:kind " per fallback, for failure messages
};

Outcome track(TrackerMode mode, bool features = true, bool scan = true) {
  const Drive d = makeDrive();
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = mode;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  Outcome o;
  for (size_t k = 0; k < d.t.size(); ++k) {
    FrameDiagnostics diag;
    tracker.process(measure(d, k, features, scan), &diag);
    if (diag.fallback != Fallback::kNone) {
      ++o.fallbacks;
      o.fallback_log += std::to_string(k) + ":" + fallbackName(diag.fallback) + "(" +
                        std::to_string(diag.scan_inliers) + "/" + std::to_string(diag.scan_correspondences) + "/" + std::to_string(diag.scan_points) + ") ";
    }
  }
  const auto traj = tracker.trajectory();
  o.final_error = (traj.back().second.translation() - d.T_W_B.back().translation()).norm();
  const SE2 odom_end = d.T_W_B[0] * odom.relative(d.t.front(), d.t.back());
  o.odometry_error = (odom_end.translation() - d.T_W_B.back().translation()).norm();
  o.keyframes = static_cast<int>(tracker.keyframes().size());
  return o;
}

// Each mode beats the drifting odometry on a 6 m drive. Measured when this test was written:
// final position error fused 0.0004 m, feature 0.0016 m, scan 0.0015 m, odometry 0.183 m; the
// bound 0.02 m leaves a wide margin and still fails a tracker that only follows the odometry.
TEST(PoseTrackerTest, EveryModeBeatsTheOdometry) {
  for (TrackerMode mode : {TrackerMode::kFused, TrackerMode::kFeature, TrackerMode::kScan}) {
    const Outcome o = track(mode);
    EXPECT_GT(o.odometry_error, 0.15) << trackerModeName(mode);
    EXPECT_LT(o.final_error, 0.02) << trackerModeName(mode);
    EXPECT_EQ(o.fallbacks, 0) << trackerModeName(mode) << ": " << o.fallback_log;
    // A keyframe every 1.5 m: about four on 6 m.
    EXPECT_GE(o.keyframes, 4) << trackerModeName(mode);
    EXPECT_LE(o.keyframes, 6) << trackerModeName(mode);
  }
}

TEST(PoseTrackerTest, WithoutMeasurementsItFallsBackToTheOdometry) {
  const Outcome o = track(TrackerMode::kFused, false, false);
  EXPECT_EQ(o.fallbacks, static_cast<int>(makeDrive().t.size()) - 1);
  EXPECT_NEAR(o.final_error, o.odometry_error, 1e-6);
}

TEST(PoseTrackerTest, FusedModeGoesOnWithOneMeasurementLeft) {
  EXPECT_LT(track(TrackerMode::kFused, true, false).final_error, 0.05);  // no scan
  EXPECT_LT(track(TrackerMode::kFused, false, true).final_error, 0.05);  // no features
}

// The direct matcher only looks 0.1 m around the prediction, but PL-ICP can converge anywhere:
// a scan that is wrong as a whole (here: rendered 0.5 m off) gives a confident, wrong motion,
// which the odometry check replaces.
TEST(PoseTrackerTest, TheOdometryCheckReplacesAWildEstimate) {
  const Drive d = makeDrive(2.0);
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = TrackerMode::kScan;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  int checked = 0;
  for (size_t k = 0; k < d.t.size(); ++k) {
    FrameMeasurement m = measure(d, k, false, true);
    if (k == 20) m.scan = testing::roomScan(d.T_W_B[k] * SE2(0.5, 0.0, 0.0), 0.01, k);
    FrameDiagnostics diag;
    tracker.process(m, &diag);
    if (k == 20) {
      EXPECT_EQ(diag.fallback, Fallback::kOdometryCheck);
      ++checked;
    } else if (k > 0) {
      EXPECT_EQ(diag.fallback, Fallback::kNone) << k;
    }
  }
  EXPECT_EQ(checked, 1);
  // Without the check the wrong motion goes through.
  p.use_odometry_check = false;
  PoseTracker unchecked(odom, p, d.T_W_B[0]);
  for (size_t k = 0; k <= 20; ++k) {
    FrameMeasurement m = measure(d, k, false, true);
    if (k == 20) m.scan = testing::roomScan(d.T_W_B[k] * SE2(0.5, 0.0, 0.0), 0.01, k);
    const SE2 T = unchecked.process(m);
    // (The odometry prior pulls the wrong scan part of the way back: 0.11 m of its 0.5 m remain.)
    if (k == 20) {
      EXPECT_GT((T.translation() - d.T_W_B[k].translation()).norm(), 0.05);
    }
  }
}

// The consistency gate: from frame 10 on, the current scan is seen from 8 cm beside the true
// pose (a segmentation error that moves the whole contour), while the features are right. Against
// a keyframe from before frame 10 the two blocks disagree: the gate drops the scan and the fused
// pose in the keyframe is the features'; without the gate the scan's pull, small as its weight is,
// shows in it.
struct GateRun {
  double max_error = 0.0;  // m, of the pose in the keyframe, over the disagreeing frames
  int disagreeing = 0, dropped = 0;
};

GateRun trackWithShiftedScans(bool gate) {
  const Drive d = makeDrive(2.0);
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = TrackerMode::kFused;
  p.use_local_ba = false;
  p.fusion.consistency_gate = gate;
  // Scans that claim to be as good as their residuals say (as exact segmentation's are), so that
  // their weight alone does not keep them from pulling.
  p.fusion.scan_inflation = 1.0;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  GateRun r;
  for (size_t k = 0; k < d.t.size(); ++k) {
    FrameMeasurement m = measure(d, k, true, true);
    if (k >= 10) m.scan = testing::roomScan(d.T_W_B[k] * SE2(0.0, 0.08, 0.0), 0.01, k);
    FrameDiagnostics diag;
    tracker.process(m, &diag);
    if (k >= 10 && diag.kf_frame < 10) {
      const SE2 truth = d.T_W_B[diag.kf_frame].inverse() * d.T_W_B[k];
      r.max_error = std::max(r.max_error, (diag.T_kf_frame.translation() - truth.translation()).norm());
      ++r.disagreeing;
      r.dropped += diag.gate == Gate::kScanDropped;
      EXPECT_EQ(diag.fallback, Fallback::kNone) << k;
    }
  }
  return r;
}

TEST(PoseTrackerTest, TheConsistencyGateDropsAScanThatDisagreesWithTheFeatures) {
  const GateRun gated = trackWithShiftedScans(true);
  const GateRun ungated = trackWithShiftedScans(false);
  std::printf("gated: %d of %d dropped, max error %.5f m; ungated %.5f m\n", gated.dropped,
              gated.disagreeing, gated.max_error, ungated.max_error);
  EXPECT_GE(gated.disagreeing, 20);
  EXPECT_EQ(gated.dropped, gated.disagreeing);
  EXPECT_EQ(ungated.dropped, 0);
  EXPECT_LT(gated.max_error, 0.002);
  EXPECT_GT(ungated.max_error, 0.01);
}

// The information weights: scans with 15 cm of independent range noise against features good to
// a centimetre. Weighed by what they know, the scans cannot spoil the features' estimate; at the
// paper's fixed w2 = 0.1 they do.
double finalErrorWithNoisyScans(FusionWeighting weighting) {
  const Drive d = makeDrive();
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = TrackerMode::kFused;
  p.fusion.weighting = weighting;
  p.fusion.consistency_gate = false;
  p.use_odometry_check = false;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  for (size_t k = 0; k < d.t.size(); ++k) {
    FrameMeasurement m = measure(d, k, true, true);
    m.scan = testing::roomScan(d.T_W_B[k], 0.15, k);
    tracker.process(m);
  }
  return (tracker.trajectory().back().second.translation() - d.T_W_B.back().translation()).norm();
}

TEST(PoseTrackerTest, InformationWeightsKeepNoisyScansFromSpoilingTheFeatures) {
  const double feature_only = track(TrackerMode::kFeature).final_error;
  const double information = finalErrorWithNoisyScans(FusionWeighting::kInformation);
  const double paper = finalErrorWithNoisyScans(FusionWeighting::kPaper);
  std::printf("final error: feature-only %.5f m, fused information %.5f m, fused paper %.5f m\n",
              feature_only, information, paper);
  EXPECT_LT(information, feature_only * 1.5 + 0.001);
  EXPECT_GT(paper, 2.0 * information);
  EXPECT_EQ(fusionWeightingFromName("paper"), FusionWeighting::kPaper);
  EXPECT_STREQ(fusionWeightingName(FusionWeighting::kInformation), "information");
  EXPECT_THROW(fusionWeightingFromName("equal"), InputError);
}

// The odometry prior: scans with 15 cm of independent range noise alone, in scan-only mode. With
// the odometry as a prior (its CAN-model covariance) the scans cannot take the pose farther than
// the odometry's uncertainty allows; without it they do.
double scanOnlyErrorWithNoisyScans(bool odometry_prior) {
  const Drive d = makeDrive();
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = TrackerMode::kScan;
  p.fusion.odometry_prior = odometry_prior;
  p.use_odometry_check = false;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  double worst = 0.0;
  for (size_t k = 0; k < d.t.size(); ++k) {
    FrameMeasurement m = measure(d, k, false, true);
    m.scan = testing::roomScan(d.T_W_B[k], 0.15, k);
    FrameDiagnostics diag;
    tracker.process(m, &diag);
    if (k > 0) {
      const SE2 truth = d.T_W_B[diag.kf_frame].inverse() * d.T_W_B[k];
      worst = std::max(worst, (diag.T_kf_frame.translation() - truth.translation()).norm());
    }
  }
  return worst;
}

TEST(PoseTrackerTest, TheOdometryPriorHoldsVagueScans) {
  const double with = scanOnlyErrorWithNoisyScans(true), without = scanOnlyErrorWithNoisyScans(false);
  std::printf("worst pose in keyframe, scan-only with 15 cm noise: prior %.4f m, none %.4f m\n", with, without);
  EXPECT_LT(with, 0.7 * without);
}

// A fallback takes the odometry since the keyframe. Frame 20's features are all seen 4 cm off
// (within what the odometry check lets through); frames 21-24 have no measurements. Their poses
// are the keyframe's composed with the odometry since it, to the last bit, and not frame 20's
// error carried on by the odometry's step.
TEST(PoseTrackerTest, AFallbackTakesTheOdometrySinceTheKeyframe) {
  const Drive d = makeDrive(2.0);
  const MotionPrediction odom(d.can, kWheelbase);
  TrackerParams p;
  p.mode = TrackerMode::kFeature;
  p.use_local_ba = false;
  PoseTracker tracker(odom, p, d.T_W_B[0]);
  SE2 T20;
  for (size_t k = 0; k <= 24; ++k) {
    FrameMeasurement m = measure(d, k, k <= 20, false);
    if (k == 20)
      for (GroundFeature& f : m.features.features) f.p_B += Eigen::Vector2d(0.04, 0.0);
    FrameDiagnostics diag;
    const SE2 T = tracker.process(m, &diag);
    if (k == 20) {
      ASSERT_EQ(diag.fallback, Fallback::kNone);
      T20 = diag.T_kf_frame;
      EXPECT_GT((T.translation() - d.T_W_B[k].translation()).norm(), 0.03);
    }
    if (k > 20) {
      ASSERT_EQ(diag.fallback, Fallback::kTooFewMeasurements) << k;
      EXPECT_EQ(diag.T_kf_frame.x(), diag.T_kf_odometry.x()) << k;
      EXPECT_EQ(diag.T_kf_frame.y(), diag.T_kf_odometry.y()) << k;
      EXPECT_EQ(diag.T_kf_frame.theta(), diag.T_kf_odometry.theta()) << k;
      // Frame 20's 4 cm are not inherited.
      const SE2 chained = T20 * odom.relative(d.t[20], d.t[k]);
      EXPECT_GT((chained.translation() - diag.T_kf_frame.translation()).norm(), 0.03) << k;
    }
  }
}

TEST(PoseTrackerTest, ModeNames) {
  EXPECT_EQ(trackerModeFromName("scan"), TrackerMode::kScan);
  EXPECT_STREQ(trackerModeName(TrackerMode::kFused), "fused");
  EXPECT_THROW(trackerModeFromName("lidar"), InputError);
}

}  // namespace
}  // namespace vilivo
