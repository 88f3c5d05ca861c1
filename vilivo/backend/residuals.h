// The two residuals of the paper's equations (1) and (4), on a planar pose x = (tx, ty, theta)
// that maps a frame's base B into the keyframe's:
//  - phi, a feature: a ground point seen in the frame, moved into the keyframe, minus where the
//    keyframe sees it (2D, metres);
//  - psi, a scan point: its distance from the keyframe scan's line through its correspondence
//    (point-to-line, 1D, metres).
#pragma once

#include <Eigen/Core>

namespace vilivo {

// A ground point p_kf of the keyframe matched to p_cur of the current frame, both in their B.
struct FeatureMatch {
  Eigen::Vector2d p_kf;
  Eigen::Vector2d p_cur;
};

// A scan point p_cur of the current frame on the keyframe scan's line through q_kf with unit
// normal n_kf.
struct ScanLineMatch {
  Eigen::Vector2d p_cur;
  Eigen::Vector2d q_kf;
  Eigen::Vector2d n_kf;
};

template <typename T>
void transformPoint(const T* x, const Eigen::Vector2d& p, T* out) {
  using std::cos;
  using std::sin;
  const T c = cos(x[2]), s = sin(x[2]);
  out[0] = c * T(p.x()) - s * T(p.y()) + x[0];
  out[1] = s * T(p.x()) + c * T(p.y()) + x[1];
}

struct FeatureResidual {
  explicit FeatureResidual(const FeatureMatch& m) : m(m) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T p[2];
    transformPoint(x, m.p_cur, p);
    r[0] = p[0] - T(m.p_kf.x());
    r[1] = p[1] - T(m.p_kf.y());
    return true;
  }
  FeatureMatch m;
};

// The feature residual with the keyframe's point a variable (local bundle adjustment).
struct FeaturePointResidual {
  explicit FeaturePointResidual(const Eigen::Vector2d& p_cur) : p_cur(p_cur) {}
  template <typename T>
  bool operator()(const T* x, const T* point_kf, T* r) const {
    T p[2];
    transformPoint(x, p_cur, p);
    r[0] = p[0] - point_kf[0];
    r[1] = p[1] - point_kf[1];
    return true;
  }
  Eigen::Vector2d p_cur;
};

// A keyframe's own observation of its point (its pose is the identity).
struct AnchorResidual {
  explicit AnchorResidual(const Eigen::Vector2d& p_kf) : p_kf(p_kf) {}
  template <typename T>
  bool operator()(const T* point_kf, T* r) const {
    r[0] = point_kf[0] - T(p_kf.x());
    r[1] = point_kf[1] - T(p_kf.y());
    return true;
  }
  Eigen::Vector2d p_kf;
};

struct ScanResidual {
  explicit ScanResidual(const ScanLineMatch& m) : m(m) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T p[2];
    transformPoint(x, m.p_cur, p);
    r[0] = T(m.n_kf.x()) * (p[0] - T(m.q_kf.x())) + T(m.n_kf.y()) * (p[1] - T(m.q_kf.y()));
    return true;
  }
  ScanLineMatch m;
};

}  // namespace vilivo
