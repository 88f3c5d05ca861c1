#include "vilivo/core/camera_model.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace vilivo {

double CameraModel::maxTheta() const { return 0.5 * fov_deg_ * M_PI / 180.0; }

bool CameraModel::inFieldOfView(const Eigen::Vector3d& p_C) const {
  Eigen::Vector2d px;
  return project(p_C, &px);
}

bool CameraModel::isValidPixel(const Eigen::Vector2d& px) const {
  Eigen::Vector3d b;
  return inImage(px) && unproject(px, &b);
}

// The derivative of unproject follows from that of project. project is constant along the ray,
// and unproject returns unit vectors, so d bearing / d px lies in the tangent plane of the unit
// sphere at the bearing: with an orthonormal tangent basis T (3x2), J_unproject = T (J_project T)^-1,
// the unique tangent map whose composition with J_project is the identity.
bool CameraModel::unproject(const Eigen::Vector2d& px, Eigen::Vector3d* bearing,
                            Jacobian32* J_px) const {
  Eigen::Vector3d b;
  if (!unprojectBearing(px, &b)) return false;
  if (bearing) *bearing = b;
  if (J_px) {
    Eigen::Vector2d px_back;
    Jacobian23 J_p;
    if (!project(b, &px_back, &J_p)) return false;
    const Eigen::Vector3d helper =
        std::abs(b.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = b.cross(helper).normalized();
    T.col(1) = b.cross(T.col(0));
    const Eigen::Matrix2d A = J_p * T;
    if (std::abs(A.determinant()) < 1e-300) return false;
    *J_px = T * A.inverse();
  }
  return true;
}

std::string CameraModel::validate() const {
  std::ostringstream err;
  if (width_ <= 0 || height_ <= 0) {
    err << "a positive resolution, found " << width_ << "x" << height_;
    return err.str();
  }
  if (!(fov_deg_ > 0.0 && fov_deg_ < 360.0)) {
    err << "fov_deg in (0, 360), found " << fov_deg_;
    return err.str();
  }
  for (const auto& [name, value] : params()) {
    if (!std::isfinite(value)) {
      err << "a finite value for intrinsics." << name << ", found " << value;
      return err.str();
    }
  }
  // The image radius must grow strictly with the angle off axis, in every direction, up to the
  // declared field of view; otherwise two directions share a pixel and unproject is ambiguous.
  const double theta_max = maxTheta();
  constexpr int kAngleSteps = 2000;
  for (int az = 0; az < 8; ++az) {
    const double phi = az * M_PI / 4.0;
    Eigen::Vector2d centre;
    if (!project(Eigen::Vector3d::UnitZ(), &centre)) return "a lens that sees along its optical axis";
    double last_radius = 0.0;
    for (int i = 1; i <= kAngleSteps; ++i) {
      // The last step a hair inside the edge: atan2 of the direction may round past theta_max.
      const double theta = theta_max * i / kAngleSteps * (i == kAngleSteps ? 1.0 - 1e-12 : 1.0);
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      Eigen::Vector2d px;
      if (!project(d, &px)) {
        err << "a lens that sees the whole declared field of view (fov_deg " << fov_deg_
            << "), but directions " << theta * 180.0 / M_PI << " deg off axis do not project";
        return err.str();
      }
      const double radius = (px - centre).norm();
      if (!std::isfinite(radius) || radius <= last_radius) {
        err << "a lens mapping that is monotonic over the declared field of view (fov_deg "
            << fov_deg_ << "), but the image radius stops growing at " << theta * 180.0 / M_PI
            << " deg off axis";
        return err.str();
      }
      last_radius = radius;
    }
  }
  return {};
}

}  // namespace vilivo
