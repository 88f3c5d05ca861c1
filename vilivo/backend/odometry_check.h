// The odometry check: is a visual estimate of the motion since the keyframe consistent with the
// vehicle odometry over the same interval?
//
// The paper replaces the visual step by the odometry when the two differ by more than 0.2 m or
// 0.1 rad, whatever the interval. Here the threshold follows how far the odometry itself can be
// off after the distance driven since the keyframe. The CAN dead reckoning of the Ackermann model
// (motion_prediction.h) errs mostly through two slowly varying errors:
//
//  - a wheel-speed scale error e (tyre radius, load): the travelled distance d is off by e d, along
//    the final direction of travel, and the heading change theta by e theta;
//  - a steering-angle bias b (alignment, sensor offset): the curvature tan(delta) / L is off by about
//    b / L, so after a path of length d the heading is off by d b / L and the position by about
//    d^2 b / (2 L) across the direction of travel (the integral of the heading error).
//    (Both to first order, with tan' = 1: at 10 degrees of steering the bias' effect is 3 % more.)
//
// Taken as zero-mean with standard deviations sigma_s and sigma_b, these give a covariance of
// (tx, ty, theta) that grows like d (translation) and d (heading) and d^2 (lateral); floors stand
// for the rest (white CAN noise and quantisation, the timing of frames against CAN samples, the
// visual estimate's own error beyond its covariance). The check is a chi-square test of the
// difference between the visual estimate and the odometry under the sum of both covariances.
// Its defaults are the CAN noise of the committed scenarios (1.5 % scale, 0.3 degree bias): a
// real car sets them from its own odometry's specification or a calibration drive.
#pragma once

#include <Eigen/Core>

#include "vilivo/core/se2.h"

namespace vilivo {

struct OdometryNoiseModel {
  double speed_scale_sigma = 0.015;     // relative wheel-speed scale error
  double steering_bias_sigma_deg = 0.3;  // steering-angle bias, degrees
  double translation_floor = 0.03;       // m
  double rotation_floor = 0.01;          // rad
};

// The covariance of (tx, ty, theta) of the odometry's motion T_kf_cur over its interval, for a
// vehicle of the given wheelbase. The path length is taken as |t| (keyframes are at most a few
// metres and a fraction of a radian apart, where the chord and the arc differ by under 2 %).
Eigen::Matrix3d odometryCovariance(const SE2& T_kf_cur, double wheelbase, const OdometryNoiseModel& model);

}  // namespace vilivo
