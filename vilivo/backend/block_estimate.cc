#include "vilivo/backend/block_estimate.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vilivo/backend/ransac.h"

namespace vilivo {

namespace {

// d(R(theta) p) / d theta.
Eigen::Vector2d rotatedDerivative(const SE2& T, const Eigen::Vector2d& p) {
  const double c = std::cos(T.theta()), s = std::sin(T.theta());
  return {-s * p.x() - c * p.y(), c * p.x() - s * p.y()};
}

// sigma^2 * inflation * N^-1, or invalid when N does not fix the pose.
bool covarianceFrom(const Eigen::Matrix3d& N, double sigma2, double inflation, Eigen::Matrix3d* cov) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const Eigen::Vector3d d = ldlt.vectorD();
  if (d.minCoeff() <= 1e-12 * std::max(1.0, d.maxCoeff())) return false;
  *cov = sigma2 * inflation * ldlt.solve(Eigen::Matrix3d::Identity());
  return cov->allFinite();
}

}  // namespace

Eigen::Vector3d poseDifference(const SE2& a, const SE2& b) {
  return {a.x() - b.x(), a.y() - b.y(), wrapAngle(a.theta() - b.theta())};
}

double mahalanobis2(const SE2& a, const SE2& b, const Eigen::Matrix3d& cov) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(cov);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 0.0)
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d d = poseDifference(a, b);
  return d.dot(ldlt.solve(d));
}

BlockEstimate featureBlock(const std::vector<FeatureMatch>& matches, double sigma_floor,
                           double inflation) {
  BlockEstimate b;
  b.points = static_cast<int>(matches.size());
  if (matches.size() < 3) return b;
  std::vector<Eigen::Vector2d> kf, cur;
  kf.reserve(matches.size());
  cur.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    kf.push_back(m.p_kf);
    cur.push_back(m.p_cur);
  }
  SE2 T;
  if (!fitRigid2d(kf, cur, {}, &T)) return b;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  double rss = 0.0;
  for (const FeatureMatch& m : matches) {
    rss += (T * m.p_cur - m.p_kf).squaredNorm();
    Eigen::Matrix<double, 2, 3> J;
    J.leftCols<2>().setIdentity();
    J.col(2) = rotatedDerivative(T, m.p_cur);
    N += J.transpose() * J;
  }
  const double sigma2 = std::max(rss / (2.0 * static_cast<double>(matches.size()) - 3.0),
                                 sigma_floor * sigma_floor);
  if (!covarianceFrom(N, sigma2, inflation, &b.covariance)) return b;
  b.valid = true;
  b.T_kf_frame = T;
  b.point_sigma = std::sqrt(sigma2);
  return b;
}

Eigen::Matrix3d pointToLineNormalMatrix(const std::vector<ScanLineMatch>& lines, const SE2& T) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  for (const ScanLineMatch& m : lines) {
    const Eigen::Vector3d j(m.n_kf.x(), m.n_kf.y(), m.n_kf.dot(rotatedDerivative(T, m.p_cur)));
    N += j * j.transpose();
  }
  return N;
}

BlockEstimate scanBlock(const std::vector<ScanLineMatch>& lines, const SE2& T, double sigma_floor,
                        double inflation) {
  BlockEstimate b;
  b.points = static_cast<int>(lines.size());
  if (lines.size() < 4) return b;
  double rss = 0.0;
  for (const ScanLineMatch& m : lines) {
    const double r = m.n_kf.dot(T * m.p_cur - m.q_kf);
    rss += r * r;
  }
  const double sigma2 =
      std::max(rss / (static_cast<double>(lines.size()) - 3.0), sigma_floor * sigma_floor);
  if (!covarianceFrom(pointToLineNormalMatrix(lines, T), sigma2, inflation, &b.covariance)) return b;
  b.valid = true;
  b.T_kf_frame = T;
  b.point_sigma = std::sqrt(sigma2);
  return b;
}

}  // namespace vilivo
