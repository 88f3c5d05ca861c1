#include "vilivo/backend/scan_matcher.h"

#include "vilivo/backend/block_estimate.h"
#include "vilivo/core/counter_rng.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace vilivo {

bool solvePointToLine(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q,
                      const std::vector<Eigen::Vector2d>& n, SE2* T, const PointToLinePrior* prior) {
  // Residual i: A_i x - b_i with x = (tx, ty, cos, sin),
  // A_i = (nx, ny, nx px + ny py, ny px - nx py), b_i = n . q.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector4d a(n[i].x(), n[i].y(), n[i].x() * p[i].x() + n[i].y() * p[i].y(),
                            n[i].y() * p[i].x() - n[i].x() * p[i].y());
    M += a * a.transpose();
    g += a * n[i].dot(q[i]);
  }
  if (p.size() < 3) return false;
  if (prior) {
    // weight * (t - t0)^2 on the translation; on the rotation r = (cos, sin), weight * |r - r0|^2
    // = const - 2 weight r0 . r under |r| = 1: only the linear term counts.
    M(0, 0) += prior->weight.x();
    M(1, 1) += prior->weight.y();
    g.x() += prior->weight.x() * prior->T.x();
    g.y() += prior->weight.y() * prior->T.y();
    g.z() += prior->weight.z() * std::cos(prior->T.theta());
    g.w() += prior->weight.z() * std::sin(prior->T.theta());
  }
  const Eigen::Matrix2d Mtt = M.topLeftCorner<2, 2>(), Mtr = M.topRightCorner<2, 2>();
  const Eigen::Matrix2d Mrr = M.bottomRightCorner<2, 2>();
  if (std::abs(Mtt.determinant()) < 1e-9 * std::max(1.0, Mtt.squaredNorm())) return false;
  const Eigen::Matrix2d Mtt_inv = Mtt.inverse();
  // t = Mtt^-1 (g_t - Mtr r); what is left is min r^T S r - 2 h^T r subject to |r| = 1.
  const Eigen::Matrix2d S = Mrr - Mtr.transpose() * Mtt_inv * Mtr;
  const Eigen::Vector2d h = g.tail<2>() - Mtr.transpose() * Mtt_inv * g.head<2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (S + S.transpose()));
  const Eigen::Vector2d e = es.eigenvalues();  // increasing
  const Eigen::Vector2d hp = es.eigenvectors().transpose() * h;
  // The minimum has (S + lambda I) r = h with lambda >= -e_min, where
  // f(lambda) = sum hp_k^2 / (e_k + lambda)^2 falls from +inf to 0: one root.
  const auto f = [&](double lambda) {
    const double a = hp.x() / (e.x() + lambda), b = hp.y() / (e.y() + lambda);
    return a * a + b * b - 1.0;
  };
  const double hn = h.norm();
  Eigen::Vector2d r;
  double lo = -e.x(), hi = hn - e.x();
  if (hn < 1e-15 || !(f(lo + 1e-12 * std::max(1.0, std::abs(lo))) > 0.0)) {
    // The "hard case": the constraint is met at lambda = -e_min, along the first eigenvector.
    const double d = e.y() - e.x();
    const double r2 = d > 1e-15 ? hp.y() / d : 0.0;
    const double r1 = std::sqrt(std::max(0.0, 1.0 - r2 * r2));
    r = es.eigenvectors() * Eigen::Vector2d(r1, r2);
  } else {
    for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) > 0.0 ? lo : hi) = mid;
    }
    const double lambda = 0.5 * (lo + hi);
    r = es.eigenvectors() *
        Eigen::Vector2d(hp.x() / (e.x() + lambda), hp.y() / (e.y() + lambda));
  }
  if (!r.allFinite() || r.norm() < 1e-12) return false;
  r.normalize();
  const Eigen::Vector2d t = Mtt_inv * (g.head<2>() - Mtr * r);
  *T = SE2(t, std::atan2(r.y(), r.x()));
  return T->translation().allFinite();
}

namespace {

// The reference scan's valid points, bucketed on a flat grid (cells in CSR order, their
// coordinates stored in that order too) for nearest-neighbour queries.
class ReferenceIndex {
 public:
  ReferenceIndex(const LaserScan& ref, double cell) : cell_(cell) {
    point_.resize(ref.size());
    valid_.resize(ref.size());
    lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo_;
    for (size_t i = 0; i < ref.size(); ++i) {
      valid_[i] = ref.valid[i] && std::isfinite(ref.range[i]);
      if (!valid_[i]) continue;
      point_[i] = ref.point_B(i);
      lo_ = lo_.cwiseMin(point_[i]);
      hi = hi.cwiseMax(point_[i]);
    }
    if (!(lo_.x() <= hi.x())) return;  // no valid point
    nx_ = static_cast<int>((hi.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi.y() - lo_.y()) / cell_) + 1;
    start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
    for (size_t i = 0; i < point_.size(); ++i)
      if (valid_[i]) ++start_[cellIndex(point_[i]) + 1];
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    ids_.resize(start_.back());
    xs_.resize(start_.back());
    ys_.resize(start_.back());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < point_.size(); ++i) {
      if (!valid_[i]) continue;
      const int k = fill[cellIndex(point_[i])]++;
      ids_[k] = static_cast<int>(i);
      xs_[k] = point_[i].x();
      ys_[k] = point_[i].y();
    }
  }

  bool valid(int i) const { return i >= 0 && i < static_cast<int>(valid_.size()) && valid_[i]; }
  const Eigen::Vector2d& point(int i) const { return point_[i]; }
  int size() const { return static_cast<int>(valid_.size()); }

  // The nearest valid point within max_dist (the lowest index among equals), or -1.
  int nearest(const Eigen::Vector2d& p, double max_dist) const {
    if (nx_ == 0) return -1;
    const int cx = static_cast<int>(std::floor((p.x() - lo_.x()) / cell_));
    const int cy = static_cast<int>(std::floor((p.y() - lo_.y()) / cell_));
    const int rings = static_cast<int>(std::ceil(max_dist / cell_)) + 1;
    // Every cell of ring r >= 1 lies beyond r - 1 whole cells and the gap from p to the nearest
    // edge of its own cell (less a nanometre for the rounding of the cell indices).
    const double fx = p.x() - lo_.x() - cx * cell_, fy = p.y() - lo_.y() - cy * cell_;
    const double edge = std::max(0.0, std::min({fx, cell_ - fx, fy, cell_ - fy}) - 1e-9);
    int best = -1;
    double best_d2 = max_dist * max_dist;
    for (int ring = 0; ring <= rings; ++ring) {
      const double ring_min = (ring - 1) * cell_ + edge;
      if (ring > 0 && ring_min * ring_min > best_d2) break;
      const int y0 = std::max(cy - ring, 0), y1 = std::min(cy + ring, ny_ - 1);
      for (int y = y0; y <= y1; ++y) {
        const bool edge_row = y == cy - ring || y == cy + ring;
        const int step = edge_row ? 1 : 2 * ring;
        for (int x = cx - ring; x <= cx + ring; x += std::max(step, 1)) {
          if (x < 0 || x >= nx_) continue;
          const size_t c = static_cast<size_t>(y) * nx_ + x;
          for (int k = start_[c]; k < start_[c + 1]; ++k) {
            const double dx = xs_[k] - p.x(), dy = ys_[k] - p.y();
            const double d2 = dx * dx + dy * dy;
            if (d2 < best_d2 || (d2 == best_d2 && ids_[k] < best)) {
              best_d2 = d2;
              best = ids_[k];
            }
          }
        }
      }
    }
    return best;
  }

 private:
  size_t cellIndex(const Eigen::Vector2d& q) const {
    const int x = std::min(nx_ - 1, static_cast<int>((q.x() - lo_.x()) / cell_));
    const int y = std::min(ny_ - 1, static_cast<int>((q.y() - lo_.y()) / cell_));
    return static_cast<size_t>(y) * nx_ + x;
  }

  double cell_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<Eigen::Vector2d> point_;
  std::vector<uint8_t> valid_;
  std::vector<int> start_, ids_;
  std::vector<double> xs_, ys_;  // the points of ids_, in the same (cell) order
};

double pointToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

struct Iteration {
  std::vector<ScanCorrespondence> corr;
  std::vector<int> k;  // the sensor point's position in the valid-point list, per correspondence
  double error = 0.0;
};

// Correspondences of the sensor points moved by T, after outlier rejection.
Iteration correspond(const ReferenceIndex& ref, const std::vector<int>& sens_ids,
                     const std::vector<Eigen::Vector2d>& sens_pts, const SE2& T,
                     const ScanMatcherParams& prm) {
  Iteration it;
  std::vector<ScanCorrespondence> cand;
  std::vector<int> cand_k;
  cand.reserve(sens_pts.size());
  cand_k.reserve(sens_pts.size());
  const Eigen::Matrix2d R = T.rotation();  // T * p, without a sine and cosine per point
  const Eigen::Vector2d t = T.translation();
  for (size_t k = 0; k < sens_pts.size(); ++k) {
    const Eigen::Vector2d p = R * sens_pts[k] + t;
    const int j1 = ref.nearest(p, prm.max_correspondence_dist);
    if (j1 < 0) continue;
    // The second point: the nearer of j1's valid neighbours in ray order.
    int j2 = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int j : {j1 - 1, j1 + 1}) {
      if (!ref.valid(j)) continue;
      const double d = (ref.point(j) - p).squaredNorm();
      if (d < best) {
        best = d;
        j2 = j;
      }
    }
    if (j2 < 0) continue;
    ScanCorrespondence c;
    c.sens = sens_ids[k];
    c.ref1 = j1;
    c.ref2 = j2;
    c.distance = pointToSegment(p, ref.point(j1), ref.point(j2));
    cand.push_back(c);
    cand_k.push_back(static_cast<int>(k));
  }
  if (cand.empty()) return it;
  // Trim: a fixed share of the worst, and those beyond a multiple of a quantile.
  std::vector<double> d;
  d.reserve(cand.size());
  for (const auto& c : cand) d.push_back(c.distance);
  const auto quantile = [&](double q) {
    const size_t i = std::min(d.size() - 1, static_cast<size_t>(std::floor(q * (d.size() - 1))));
    std::nth_element(d.begin(), d.begin() + static_cast<long>(i), d.end());
    return d[i];
  };
  const double limit = std::min(quantile(prm.outliers_maxPerc),
                                prm.outliers_adaptive_mult * quantile(prm.outliers_adaptive_order));
  // Of sensor points sharing a reference point j1, keep the nearest (the first among equals).
  std::vector<int> owner;
  if (prm.outliers_remove_doubles) {
    owner.assign(static_cast<size_t>(ref.size()), -1);
    for (size_t i = 0; i < cand.size(); ++i) {
      if (cand[i].distance > limit) continue;
      int& o = owner[cand[i].ref1];
      if (o < 0 || cand[i].distance < cand[o].distance) o = static_cast<int>(i);
    }
  }
  for (size_t i = 0; i < cand.size(); ++i) {
    if (cand[i].distance > limit) continue;
    if (prm.outliers_remove_doubles && owner[cand[i].ref1] != static_cast<int>(i)) continue;
    it.corr.push_back(cand[i]);
    it.k.push_back(cand_k[i]);
    it.error += cand[i].distance * cand[i].distance;
  }
  return it;
}

struct Run {
  bool ok = false;
  bool degenerate = false;  // a solve failed for want of geometry
  SE2 T;
  int iterations = 0;
  Iteration last;
};

Run icp(const ReferenceIndex& ref, const std::vector<int>& sens_ids,
        const std::vector<Eigen::Vector2d>& sens_pts, const SE2& start, const ScanMatcherParams& prm,
        const PointToLinePrior* prior) {
  Run run;
  SE2 T = start;
  std::vector<Eigen::Vector2d> p, q, n;
  // As CSM does: a set of correspondences seen before means the iteration cycles (noise makes
  // points hop between neighbouring segments); the solution of that set is as good as any.
  std::vector<uint64_t> seen;
  for (int iter = 0; iter < prm.max_iterations; ++iter) {
    run.iterations = iter + 1;
    Iteration cur = correspond(ref, sens_ids, sens_pts, T, prm);
    if (static_cast<int>(cur.corr.size()) < prm.min_correspondences) {
      run.last = std::move(cur);
      return run;
    }
    uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const auto& c : cur.corr)
      h = splitmix64(h ^ ((static_cast<uint64_t>(c.sens) << 40) ^ (static_cast<uint64_t>(c.ref1) << 20) ^
                          static_cast<uint64_t>(c.ref2)));
    const bool cycled = std::find(seen.begin(), seen.end(), h) != seen.end();
    seen.push_back(h);
    p.clear();
    q.clear();
    n.clear();
    for (size_t i = 0; i < cur.corr.size(); ++i) {
      const ScanCorrespondence& c = cur.corr[i];
      const int k = cur.k[i];
      const Eigen::Vector2d a = ref.point(c.ref1), b = ref.point(c.ref2);
      const Eigen::Vector2d dir = (b - a).normalized();
      p.push_back(sens_pts[k]);
      q.push_back(a);
      n.emplace_back(-dir.y(), dir.x());
    }
    SE2 next;
    if (!solvePointToLine(p, q, n, &next, prior)) {
      run.degenerate = true;
      run.last = std::move(cur);
      return run;
    }
    const SE2 delta = T.inverse() * next;
    T = next;
    run.last = std::move(cur);
    if (cycled ||
        (delta.translation().norm() < prm.epsilon_xy && std::abs(delta.theta()) < prm.epsilon_theta)) {
      run.ok = true;
      break;
    }
  }
  run.T = T;
  // The correspondences and error at the solution.
  run.last = correspond(ref, sens_ids, sens_pts, T, prm);
  run.ok = run.ok && static_cast<int>(run.last.corr.size()) >= prm.min_correspondences;
  return run;
}

}  // namespace

ScanMatchResult ScanMatcher::match(const LaserScan& ref_scan, const LaserScan& sens,
                                   const SE2& guess) const {
  const ScanMatcherParams& prm = params_;
  ScanMatchResult result;
  result.T_ref_sens = guess;
  const ReferenceIndex ref(ref_scan, 0.5);
  std::vector<int> sens_ids;
  std::vector<Eigen::Vector2d> sens_pts;
  for (size_t i = 0; i < sens.size(); ++i) {
    if (!sens.valid[i] || !std::isfinite(sens.range[i])) continue;
    sens_ids.push_back(static_cast<int>(i));
    sens_pts.push_back(sens.point_B(i));
  }
  if (static_cast<int>(sens_ids.size()) < prm.min_correspondences) return result;

  PointToLinePrior guess_prior;
  const PointToLinePrior* prior = nullptr;
  if (prm.guess_sigma.minCoeff() > 0.0) {
    guess_prior.T = guess;
    // Both terms over the point noise: sum r^2 / sigma_p^2 + (x - x0)^2 / sigma_x^2, times sigma_p^2;
    // the rotation's chord |r - r0| is the angle to second order.
    guess_prior.weight = (prm.point_sigma * prm.point_sigma) * prm.guess_sigma.cwiseInverse().cwiseAbs2();
    prior = &guess_prior;
  }
  Run best = icp(ref, sens_ids, sens_pts, guess, prm, prior);
  int iterations = best.iterations;
  const auto mean = [](const Run& r) {
    return r.last.corr.empty() ? std::numeric_limits<double>::infinity()
                               : r.last.error / r.last.corr.size();
  };
  if (prm.restart && best.ok && mean(best) > prm.restart_threshold_mean_error) {
    const SE2 base = best.T;
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(prm.restart_dt, 0, 0), Eigen::Vector3d(-prm.restart_dt, 0, 0),
          Eigen::Vector3d(0, prm.restart_dt, 0), Eigen::Vector3d(0, -prm.restart_dt, 0),
          Eigen::Vector3d(0, 0, prm.restart_dtheta), Eigen::Vector3d(0, 0, -prm.restart_dtheta)}) {
      const Run r = icp(ref, sens_ids, sens_pts, base * SE2(d.x(), d.y(), d.z()), prm, prior);
      iterations += r.iterations;
      if (r.ok && mean(r) < mean(best)) best = r;
    }
  }
  result.iterations = iterations;
  if (!best.ok) {
    result.degenerate = best.degenerate;
    return result;
  }
  const SE2 correction = guess.inverse() * best.T;
  if (std::abs(correction.theta()) > prm.max_angular_correction_deg * M_PI / 180.0 ||
      correction.translation().norm() > prm.max_linear_correction)
    return result;
  // The information of the correspondences at the solution, its conditioning and the covariance.
  std::vector<ScanLineMatch> lines;
  lines.reserve(best.last.corr.size());
  double range2 = 0.0;
  for (size_t i = 0; i < best.last.corr.size(); ++i) {
    const ScanCorrespondence& c = best.last.corr[i];
    const Eigen::Vector2d a = ref.point(c.ref1), b = ref.point(c.ref2);
    const Eigen::Vector2d dir = (b - a).normalized();
    const Eigen::Vector2d& pt = sens_pts[best.last.k[i]];
    lines.push_back({pt, a, Eigen::Vector2d(-dir.y(), dir.x())});
    range2 += pt.squaredNorm();
  }
  Eigen::Matrix3d N = pointToLineNormalMatrix(lines, best.T);
  const double rho = std::sqrt(range2 / std::max<size_t>(1, lines.size()));
  const Eigen::Vector3d scale(1.0, 1.0, rho > 0.0 ? 1.0 / rho : 1.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scale.asDiagonal() * N * scale.asDiagonal());
  const Eigen::Vector3d ev = es.eigenvalues();  // increasing
  result.information_ratio = ev.z() > 0.0 ? std::max(0.0, ev.x()) / ev.z() : 0.0;
  result.iterations = iterations;
  result.nvalid = static_cast<int>(best.last.corr.size());
  result.error = best.last.error;
  result.degenerate = result.information_ratio < prm.min_information_ratio;
  // Without a prior a degenerate match is no answer; with one, the guess fixes what the scans
  // leave open, and the covariance says how well.
  if (result.degenerate && !prior) return result;
  if (prior) N.diagonal() += prior->weight;
  const double sigma2 = lines.size() > 3 ? best.last.error / (static_cast<double>(lines.size()) - 3.0) : 0.0;
  result.covariance = sigma2 * N.inverse();
  result.valid = true;
  result.T_ref_sens = best.T;
  result.correspondences = std::move(best.last.corr);
  result.lines = std::move(lines);
  return result;
}

}  // namespace vilivo
