#include "eval/alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "vilivo/core/error.h"

namespace vilivo::eval {

AlignmentType parseAlignmentType(const std::string& name) {
  if (name == "se3") return AlignmentType::kSe3;
  if (name == "sim3") return AlignmentType::kSim3;
  if (name == "posyaw") return AlignmentType::kPosYaw;
  if (name == "none") return AlignmentType::kNone;
  throw InputError("", "--align", "one of se3, sim3, posyaw, none", "'" + name + "'");
}

std::string toString(AlignmentType type) {
  switch (type) {
    case AlignmentType::kSe3: return "se3";
    case AlignmentType::kSim3: return "sim3";
    case AlignmentType::kPosYaw: return "posyaw";
    case AlignmentType::kNone: return "none";
  }
  return "?";
}

Eigen::Isometry3d Alignment::apply(const Eigen::Isometry3d& T) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R * T.linear();
  out.translation() = apply(Eigen::Vector3d(T.translation()));
  return out;
}

double bestYaw(const Eigen::Matrix3d& C) {
  // trace(Rz(theta) C) = cos(theta) (C00 + C11) + sin(theta) (C01 - C10).
  return std::atan2(C(0, 1) - C(1, 0), C(0, 0) + C(1, 1));
}

namespace {

Eigen::Matrix3d rotZ(double theta) {
  return Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// 1/n sum (p - mu)(p - mu)^T over the first n points; its trace is their spread.
Eigen::Matrix3d positionCovariance(const std::vector<Eigen::Vector3d>& pts, std::size_t n) {
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mu += pts[i];
  mu /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) cov += (pts[i] - mu) * (pts[i] - mu).transpose();
  return cov / double(n);
}

}  // namespace

Alignment umeyama(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                  bool known_scale, bool yaw_only) {
  VILIVO_CHECK(!model.empty() && model.size() == data.size());
  const double n = double(model.size());
  Eigen::Vector3d mu_m = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < model.size(); ++i) {
    mu_m += model[i];
    mu_d += data[i];
  }
  mu_m /= n;
  mu_d /= n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // 1/n sum (m - mu_m)(d - mu_d)^T
  double sigma2 = 0.0;                          // 1/n sum |d - mu_d|^2
  for (std::size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3d m = model[i] - mu_m, d = data[i] - mu_d;
    C += m * d.transpose();
    sigma2 += d.squaredNorm();
  }
  C /= n;
  sigma2 /= n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1.0;
  Alignment a;
  if (yaw_only)
    a.R = rotZ(bestYaw(C.transpose()));  // maximise sum m^T R d = trace(R sum d m^T)
  else
    a.R = svd.matrixU() * S * svd.matrixV().transpose();
  a.scale = known_scale ? 1.0 : (svd.singularValues().asDiagonal() * S).trace() / sigma2;
  a.t = mu_m - a.scale * (a.R * mu_d);
  return a;
}

AlignmentResult alignTrajectory(const std::vector<Eigen::Isometry3d>& est,
                                const std::vector<Eigen::Isometry3d>& gt, AlignmentType type,
                                int num_frames) {
  VILIVO_CHECK(est.size() == gt.size());
  AlignmentResult r;
  if (type == AlignmentType::kNone) return r;
  if (est.empty())
    throw InputError("", "alignment", "at least one matched pose pair", "none");
  if (num_frames == 0)
    throw InputError("", "--align-frames", "a positive number of poses, or -1 for all", "0");
  std::size_t n = est.size();
  if (num_frames > 0) {
    if (std::size_t(num_frames) > est.size()) {
      r.warning = "--align-frames " + std::to_string(num_frames) + " exceeds the " +
                  std::to_string(est.size()) + " matched poses; aligned on all of them";
    } else {
      n = std::size_t(num_frames);
    }
  }
  r.frames_used = int(n);
  if (n == 1 && type != AlignmentType::kSim3) {
    const Eigen::Matrix3d& R_e = est[0].linear();
    const Eigen::Matrix3d& R_g = gt[0].linear();
    if (type == AlignmentType::kSe3)
      r.alignment.R = R_g * R_e.transpose();
    else
      r.alignment.R = rotZ(bestYaw(R_e * R_g.transpose()));
    r.alignment.t = gt[0].translation() - r.alignment.R * est[0].translation();
    return r;
  }
  if (type == AlignmentType::kSim3 && n < 2)
    throw InputError("", "--align-frames", "at least 2 poses for a sim3 alignment",
                     std::to_string(n));
  std::vector<Eigen::Vector3d> model(n), data(n);
  for (std::size_t i = 0; i < n; ++i) {
    model[i] = gt[i].translation();
    data[i] = est[i].translation();
  }
  const Eigen::Matrix3d cov = positionCovariance(data, n);
  const double s2 = cov.trace();
  if (type == AlignmentType::kSim3 && !(s2 > 1e-18))
    throw InputError("", "alignment",
                     "estimated positions that spread (sim3 needs a non-zero variance)",
                     "all " + std::to_string(n) + " aligned positions at one point");
  if (!(s2 > 1e-18) && r.warning.empty())
    r.warning = "the aligned estimate positions do not spread: the rotation of the " +
                toString(type) + " alignment is undetermined";
  // Positions along one line leave the rotation about that line undetermined: se3 and sim3 would
  // pick one from the noise (up to a half turn about the travel axis on a straight drive). For a
  // vehicle on the ground the sane choice is a rotation about the vertical alone.
  bool yaw_only = type == AlignmentType::kPosYaw;
  if (!yaw_only && s2 > 1e-18) {
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();  // increasing
    if (!(ev(1) > kCollinearExtentRatio * kCollinearExtentRatio * ev(2))) {
      yaw_only = true;
      if (r.warning.empty())
        r.warning = "the aligned estimate positions lie along one line (their second extent is under " +
                    std::to_string(static_cast<int>(100 * kCollinearExtentRatio)) +
                    " % of the first): the " + toString(type) +
                    " rotation about that line is undetermined; aligned with a rotation about the vertical "
                    "only (as posyaw)" + (type == AlignmentType::kSim3 ? ", with the sim3 scale" : "");
      r.yaw_only_fallback = true;
    }
  }
  r.alignment = umeyama(model, data, type != AlignmentType::kSim3, yaw_only);
  if (!std::isfinite(r.alignment.scale) || !(r.alignment.scale > 0.0))
    throw InputError("", "alignment", "a positive finite sim3 scale",
                     std::to_string(r.alignment.scale));
  return r;
}

}  // namespace vilivo::eval
