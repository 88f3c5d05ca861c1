#include "vilivo/backend/local_bundle_adjustment.h"

#include <ceres/ceres.h>

#include <array>
#include <memory>

#include "vilivo/backend/pose_prior_cost.h"
#include "vilivo/backend/robust_losses.h"

namespace vilivo {

LocalBaSummary solveLocalBundleAdjustment(LocalBaProblem* problem, const PoseSolverParams& params) {
  LocalBaSummary summary;
  if (problem->frames.empty()) return summary;
  RobustLosses losses(params);
  // Frames with a scan weight of their own; they outlive the problem (declared before it).
  std::vector<std::unique_ptr<ceres::LossFunction>> frame_losses;
  ceres::Problem cp(RobustLosses::problemOptions());
  std::vector<std::array<double, 3>> poses(problem->frames.size());
  std::vector<std::array<double, 2>> points(problem->points.size());
  for (size_t i = 0; i < points.size(); ++i) points[i] = {problem->points[i].x(), problem->points[i].y()};
  // The keyframe's own observations anchor its points.
  std::vector<uint8_t> used(points.size(), 0);
  for (size_t k = 0; k < problem->frames.size(); ++k) {
    const BaFrame& f = problem->frames[k];
    poses[k] = {f.T_kf_frame.x(), f.T_kf_frame.y(), f.T_kf_frame.theta()};
    for (const BaObservation& o : f.features) {
      cp.AddResidualBlock(new ceres::AutoDiffCostFunction<FeaturePointResidual, 2, 3, 2>(
                              new FeaturePointResidual(o.p_frame)),
                          losses.feature(), poses[k].data(), points[o.point].data());
      used[o.point] = 1;
      ++summary.residuals;
    }
    ceres::LossFunction* scan_loss = losses.scan();
    if (f.scan_weight >= 0.0 && !f.scan.empty()) {
      frame_losses.push_back(std::make_unique<ceres::ScaledLoss>(
          new ceres::CauchyLoss(params.cauchy_scan), f.scan_weight, ceres::TAKE_OWNERSHIP));
      scan_loss = frame_losses.back().get();
    }
    if (f.has_prior) {
      cp.AddResidualBlock(new PosePriorCost(f.prior), nullptr, poses[k].data());
      ++summary.residuals;
    }
    for (const ScanLineMatch& m : f.scan) {
      cp.AddResidualBlock(new ceres::AutoDiffCostFunction<ScanResidual, 1, 3>(new ScanResidual(m)),
                          scan_loss, poses[k].data());
      ++summary.residuals;
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!used[i]) continue;
    cp.AddResidualBlock(new ceres::AutoDiffCostFunction<AnchorResidual, 2, 2>(
                            new AnchorResidual(problem->points[i])),
                        losses.feature(), points[i].data());
  }
  if (summary.residuals == 0) return summary;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &cp, &s);
  summary.usable = s.IsSolutionUsable();
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  if (!summary.usable) return summary;
  for (size_t k = 0; k < poses.size(); ++k)
    problem->frames[k].T_kf_frame = SE2(poses[k][0], poses[k][1], poses[k][2]);
  for (size_t i = 0; i < points.size(); ++i) problem->points[i] = {points[i][0], points[i][1]};
  return summary;
}

}  // namespace vilivo
