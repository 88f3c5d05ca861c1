// Alignment of an estimated trajectory to its ground truth, as rpg_trajectory_evaluation's
// align_utils.alignTrajectory: find s, R, t with gt ~ s R est + t on the matched positions.
//  - sim3: Umeyama (1991) with scale, on the first N matched poses (N >= 2) or all of them.
//  - se3: Umeyama without scale; with N = 1, the transform that maps the first estimated pose
//    onto the first ground-truth pose.
//  - posyaw: translation and a rotation about the world z axis only (the four directions a
//    visual-inertial or wheel-odometry estimator cannot observe); Umeyama restricted to yaw, or
//    with N = 1 the yaw that best aligns the first orientations and the first positions.
//  - none: the identity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vilivo::eval {

enum class AlignmentType { kSe3, kSim3, kPosYaw, kNone };

// "se3", "sim3", "posyaw", "none". Throws InputError (field `--align`) for anything else.
AlignmentType parseAlignmentType(const std::string& name);
std::string toString(AlignmentType type);

// The similarity x -> scale * R * x + t, from the estimate's world into the ground truth's.
struct Alignment {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
  // The aligned pose: rotation R * R_est, position scale * R * p_est + t.
  Eigen::Isometry3d apply(const Eigen::Isometry3d& T) const;
};

// Umeyama's least-squares similarity with model ~ s R data + t (rpg's align_umeyama argument
// order). known_scale fixes s = 1; yaw_only restricts R to a rotation about z. Requires at least
// one point pair and equal sizes.
Alignment umeyama(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                  bool known_scale, bool yaw_only);

// The yaw angle theta that maximises trace(Rz(theta) * C).
double bestYaw(const Eigen::Matrix3d& C);

// Positions whose second extent (standard deviation across their main direction) is under this
// share of the first count as collinear: se3 and sim3 then align with a yaw-only rotation.
inline constexpr double kCollinearExtentRatio = 0.01;

struct AlignmentResult {
  Alignment alignment;
  int frames_used = 0;    // how many matched poses the alignment was estimated from
  std::string warning;    // non-empty when the alignment is ill-conditioned or N was clamped
  bool yaw_only_fallback = false;  // se3 / sim3 fell back to a yaw-only rotation (collinear positions)
};

// Aligns matched pose pairs (est[k] with gt[k]). num_frames < 0 uses all pairs; a value above
// the number of pairs is clamped with a warning. Throws InputError when the data cannot
// determine the alignment: no pairs, sim3 on fewer than two, or sim3 on estimated positions that
// do not spread (zero variance).
AlignmentResult alignTrajectory(const std::vector<Eigen::Isometry3d>& est,
                                const std::vector<Eigen::Isometry3d>& gt, AlignmentType type,
                                int num_frames);

}  // namespace vilivo::eval
