// Camera models on unit bearing vectors.
//
// A camera model maps a direction in the camera frame C (OpenCV convention: z along the optical
// axis, x right, y down) to a pixel, and a pixel back to a unit direction. Directions may point
// anywhere, behind the image plane included (z < 0): a 190 degree fisheye sees 95 degrees off its
// axis. Pixels follow OpenCV: (0, 0) is the centre of the top-left pixel, so the image spans
// [-0.5, width - 0.5) x [-0.5, height - 0.5).
//
// Every model has a declared field of view (`fov_deg`, the full cone angle about the optical
// axis): a direction farther off axis than fov/2 is outside the lens, and project() and
// unproject() say so by returning false. Jacobians are analytic and optional.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vilivo {

// (name, value) pairs of a model's intrinsics, in the order of the rig file.
using CameraParams = std::vector<std::pair<std::string, double>>;

class CameraModel {
 public:
  using Jacobian23 = Eigen::Matrix<double, 2, 3>;
  using Jacobian32 = Eigen::Matrix<double, 3, 2>;

  virtual ~CameraModel() = default;

  // "pinhole", "kannala_brandt", "radial_poly" or "double_sphere".
  virtual std::string modelName() const = 0;
  // The intrinsics by name (resolution and field of view excluded).
  virtual CameraParams params() const = 0;
  // The same lens for an image scaled by `s` in both axes (e.g. 0.5 for 1280x800 -> 640x400).
  virtual std::unique_ptr<CameraModel> scaled(double s) const = 0;

  // Projects the direction p_C (any norm > 0). Returns false when p_C is outside the field of
  // view or the model's domain; `px` is then unspecified. A pixel may fall outside the image:
  // check inImage(). J_p is d px / d p_C.
  virtual bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
                       Jacobian23* J_p = nullptr) const = 0;

  // The unit bearing of a pixel. Returns false when the pixel maps to no direction within the
  // field of view. J_px is d bearing / d px (tangent to the unit sphere).
  bool unproject(const Eigen::Vector2d& px, Eigen::Vector3d* bearing,
                 Jacobian32* J_px = nullptr) const;

  int width() const { return width_; }
  int height() const { return height_; }
  double fovDeg() const { return fov_deg_; }
  // Half the field of view, in radians: the largest angle off the optical axis.
  double maxTheta() const;

  bool inImage(const Eigen::Vector2d& px) const {
    return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < width_ - 0.5 && px.y() < height_ - 0.5;
  }
  // The valid-region test: inside the image and seen through the lens.
  bool isValidPixel(const Eigen::Vector2d& px) const;
  // Whether a direction is within the field of view (and the model's domain).
  bool inFieldOfView(const Eigen::Vector3d& p_C) const;

  // Checks that the model is usable over its declared field of view: finite parameters, and a
  // lens mapping whose image radius grows strictly with the angle off axis. Returns an empty
  // string when it is, otherwise what is wrong.
  std::string validate() const;

 protected:
  CameraModel(int width, int height, double fov_deg)
      : width_(width), height_(height), fov_deg_(fov_deg) {}
  // The bearing without the Jacobian; unproject() adds the Jacobian for every model.
  virtual bool unprojectBearing(const Eigen::Vector2d& px, Eigen::Vector3d* bearing) const = 0;

 private:
  int width_;
  int height_;
  double fov_deg_;
};

}  // namespace vilivo
