#include "vilivo/backend/pose_solver.h"

#include <ceres/ceres.h>

#include "vilivo/backend/pose_prior_cost.h"
#include "vilivo/backend/robust_losses.h"

namespace vilivo {

bool solveRelativePose(const std::vector<FeatureMatch>& features,
                       const std::vector<ScanLineMatch>& scan, const PoseSolverParams& params,
                       SE2* T_kf_cur, PoseSolveSummary* summary, const PosePrior* prior) {
  // At least three scalar equations for three unknowns.
  if (2 * features.size() + scan.size() < 3) return false;
  double x[3] = {T_kf_cur->x(), T_kf_cur->y(), T_kf_cur->theta()};
  RobustLosses losses(params);
  ceres::Problem problem(RobustLosses::problemOptions());
  for (const FeatureMatch& m : features)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<FeatureResidual, 2, 3>(new FeatureResidual(m)),
        losses.feature(), x);
  for (const ScanLineMatch& m : scan)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScanResidual, 1, 3>(new ScanResidual(m)),
                             losses.scan(), x);
  if (prior) problem.AddResidualBlock(new PosePriorCost(*prior), nullptr, x);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  if (summary) {
    summary->converged = s.termination_type == ceres::CONVERGENCE;
    summary->initial_cost = s.initial_cost;
    summary->final_cost = s.final_cost;
    summary->iterations = static_cast<int>(s.iterations.size());
  }
  if (!s.IsSolutionUsable()) return false;
  *T_kf_cur = SE2(x[0], x[1], x[2]);
  return true;
}

}  // namespace vilivo
