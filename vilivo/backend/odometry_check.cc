#include "vilivo/backend/odometry_check.h"

#include <cmath>

namespace vilivo {

Eigen::Matrix3d odometryCovariance(const SE2& T_kf_cur, double wheelbase, const OdometryNoiseModel& model) {
  const double theta = T_kf_cur.theta();
  // The signed arc length: the forward component of the motion's twist (exact on one arc).
  const double s = T_kf_cur.log().x();
  const double d = std::abs(s);
  // d(tx, ty, theta) / d(scale error): the path stretched by (1 + e) ends s e further along its
  // final tangent, and turns e times as much (the heading follows the distance).
  const Eigen::Vector3d J_scale(s * std::cos(theta), s * std::sin(theta), theta);
  // d(tx, ty, theta) / d(steering bias): the heading s / L; the position the integral of the
  // heading error u / L across the tangent, about s^2 / (2 L) across the heading two thirds of the
  // way (to the vehicle's left whichever way it drives).
  const double lateral = d * d / (2.0 * wheelbase);
  const Eigen::Vector3d J_bias(-std::sin(2.0 * theta / 3.0) * lateral, std::cos(2.0 * theta / 3.0) * lateral,
                               s / wheelbase);
  const double sigma_b = model.steering_bias_sigma_deg * M_PI / 180.0;
  Eigen::Matrix3d cov = model.speed_scale_sigma * model.speed_scale_sigma * J_scale * J_scale.transpose() +
                        sigma_b * sigma_b * J_bias * J_bias.transpose();
  cov.diagonal() += Eigen::Vector3d(model.translation_floor * model.translation_floor,
                                    model.translation_floor * model.translation_floor,
                                    model.rotation_floor * model.rotation_floor);
  return cov;
}

}  // namespace vilivo
