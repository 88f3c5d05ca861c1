#include "vilivo/backend/ransac.h"

#include <algorithm>
#include <cmath>

#include "vilivo/core/counter_rng.h"

namespace vilivo {

bool fitRigid2d(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                const std::vector<int>& indices, SE2* T) {
  const size_t n = indices.empty() ? a.size() : indices.size();
  if (n < 2) return false;
  const auto at = [&](size_t k) { return indices.empty() ? static_cast<int>(k) : indices[k]; };
  Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < n; ++k) {
    ca += a[at(k)];
    cb += b[at(k)];
  }
  ca /= static_cast<double>(n);
  cb /= static_cast<double>(n);
  // The rotation maximising sum (a - ca) . R (b - cb): atan2 of the summed cross and dot.
  double sdot = 0.0, scross = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d da = a[at(k)] - ca, db = b[at(k)] - cb;
    sdot += db.dot(da);
    scross += db.x() * da.y() - db.y() * da.x();
  }
  if (std::hypot(sdot, scross) < 1e-12) return false;
  const double theta = std::atan2(scross, sdot);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(theta).toRotationMatrix();
  *T = SE2(ca - R * cb, theta);
  return true;
}

RansacResult ransacRigid2d(const std::vector<Eigen::Vector2d>& a,
                           const std::vector<Eigen::Vector2d>& b, const RansacParams& params,
                           uint64_t frame) {
  RansacResult best;
  const int n = static_cast<int>(a.size());
  if (n < 2) return best;
  const double thr2 = params.inlier_threshold * params.inlier_threshold;
  const auto inliersOf = [&](const SE2& T) {
    std::vector<int> in;
    for (int i = 0; i < n; ++i)
      if ((a[i] - T * b[i]).squaredNorm() < thr2) in.push_back(i);
    return in;
  };
  int needed = params.max_iterations;
  CounterRng rng(params.seed, RandomStream::kRansac, frame);
  for (int it = 0; it < std::min(needed, params.max_iterations); ++it) {
    const int i = static_cast<int>(rng.next() % static_cast<uint64_t>(n));
    int j = static_cast<int>(rng.next() % static_cast<uint64_t>(n - 1));
    if (j >= i) ++j;
    // Two pairs whose points are too close together fix no rotation.
    if ((b[i] - b[j]).squaredNorm() < 0.01 || (a[i] - a[j]).squaredNorm() < 0.01) continue;
    SE2 T;
    if (!fitRigid2d(a, b, {i, j}, &T)) continue;
    std::vector<int> in = inliersOf(T);
    if (in.size() > best.inliers.size()) {
      best.inliers = std::move(in);
      best.T_a_b = T;
      best.valid = true;
      // Iterations needed to draw one all-inlier pair with the given confidence.
      const double w = static_cast<double>(best.inliers.size()) / n;
      const double p_fail = 1.0 - w * w;
      if (p_fail <= 1e-12) {
        needed = it + 1;
      } else {
        needed = std::min(params.max_iterations,
                          static_cast<int>(std::ceil(std::log(1.0 - params.confidence) / std::log(p_fail))));
      }
    }
  }
  if (!best.valid || best.inliers.size() < 2) return RansacResult{};
  // Refine on the inliers, then take the inliers of the refined motion.
  SE2 refined;
  if (fitRigid2d(a, b, best.inliers, &refined)) {
    std::vector<int> in = inliersOf(refined);
    if (in.size() >= best.inliers.size()) {
      best.T_a_b = refined;
      best.inliers = std::move(in);
    }
  }
  return best;
}

}  // namespace vilivo
