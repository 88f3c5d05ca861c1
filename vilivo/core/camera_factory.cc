#include "vilivo/core/camera_factory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vilivo/core/double_sphere.h"
#include "vilivo/core/error.h"
#include "vilivo/core/kannala_brandt.h"
#include "vilivo/core/pinhole.h"
#include "vilivo/core/radial_poly.h"
#include "vilivo/core/warnings.h"

namespace vilivo {

const std::vector<std::string>& cameraModelNames() {
  static const std::vector<std::string> names = {"pinhole", "kannala_brandt", "radial_poly",
                                                 "double_sphere"};
  return names;
}

std::vector<std::string> cameraParamNames(const std::string& model) {
  if (model == "pinhole") return {"fx", "fy", "cx", "cy"};
  if (model == "kannala_brandt") return {"fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4"};
  if (model == "radial_poly")
    return {"k1", "k2", "k3", "k4", "cx_offset", "cy_offset", "aspect_ratio"};
  if (model == "double_sphere") return {"fx", "fy", "cx", "cy", "xi", "alpha"};
  return {};
}

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::unique_ptr<CameraModel> makeCameraModel(const std::string& model, int width, int height,
                                             double fov_deg,
                                             const std::map<std::string, double>& intrinsics,
                                             const std::string& where,
                                             const std::string& field_prefix) {
  const std::vector<std::string> names = cameraParamNames(model);
  if (names.empty())
    throw InputError(where, field_prefix + "model", "one of " + joined(cameraModelNames()),
                     "'" + model + "'");
  for (const auto& [key, value] : intrinsics) {
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw InputError(where, field_prefix + "intrinsics." + key,
                       "only the " + model + " intrinsics (" + joined(names) + ")",
                       "unknown key '" + key + "'");
    if (!std::isfinite(value))
      throw InputError(where, field_prefix + "intrinsics." + key, "a finite number",
                       std::to_string(value));
  }
  std::vector<double> v;
  for (const auto& n : names) {
    const auto it = intrinsics.find(n);
    if (it == intrinsics.end())
      throw InputError(where, field_prefix + "intrinsics." + n,
                       "a value (" + model + " needs " + joined(names) + ")", "nothing");
    v.push_back(it->second);
  }
  if (width <= 0 || height <= 0)
    throw InputError(where, field_prefix + "resolution", "two positive integers [width, height]",
                     std::to_string(width) + "x" + std::to_string(height));
  if (!(fov_deg > 0.0 && fov_deg < 360.0))
    throw InputError(where, field_prefix + "fov_deg", "a field of view in (0, 360) degrees",
                     std::to_string(fov_deg));
  const auto build = [&](double fov_deg) {
  std::unique_ptr<CameraModel> cam;
  if (model == "pinhole") {
    if (!(fov_deg < 180.0))
      throw InputError(where, field_prefix + "fov_deg", "below 180 for a pinhole camera",
                       std::to_string(fov_deg));
    if (!(v[0] > 0.0 && v[1] > 0.0))
      throw InputError(where, field_prefix + "intrinsics.fx", "positive focal lengths fx, fy",
                       std::to_string(v[0]) + ", " + std::to_string(v[1]));
    cam = std::make_unique<Pinhole>(width, height, fov_deg, Pinhole::Intrinsics{v[0], v[1], v[2], v[3]});
  } else if (model == "kannala_brandt") {
    if (!(v[0] > 0.0 && v[1] > 0.0))
      throw InputError(where, field_prefix + "intrinsics.fx", "positive focal lengths fx, fy",
                       std::to_string(v[0]) + ", " + std::to_string(v[1]));
    cam = std::make_unique<KannalaBrandt>(
        width, height, fov_deg,
        KannalaBrandt::Intrinsics{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  } else if (model == "radial_poly") {
    if (!(v[0] > 0.0))
      throw InputError(where, field_prefix + "intrinsics.k1", "a positive k1 (pixels per radian)",
                       std::to_string(v[0]));
    if (!(v[6] > 0.0))
      throw InputError(where, field_prefix + "intrinsics.aspect_ratio", "a positive aspect ratio",
                       std::to_string(v[6]));
    cam = std::make_unique<RadialPoly>(
        width, height, fov_deg, RadialPoly::Intrinsics{v[0], v[1], v[2], v[3], v[4], v[5], v[6]});
  } else {
    if (!(v[0] > 0.0 && v[1] > 0.0))
      throw InputError(where, field_prefix + "intrinsics.fx", "positive focal lengths fx, fy",
                       std::to_string(v[0]) + ", " + std::to_string(v[1]));
    if (!(v[5] >= 0.0 && v[5] <= 1.0))
      throw InputError(where, field_prefix + "intrinsics.alpha", "alpha in [0, 1]",
                       std::to_string(v[5]));
    cam = std::make_unique<DoubleSphere>(width, height, fov_deg,
                                         DoubleSphere::Intrinsics{v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  return cam;
  };
  std::unique_ptr<CameraModel> cam = build(fov_deg);
  std::string problem = cam->validate();
  // A lens whose radius stops growing before the requested field of view (a polynomial fitted
  // to the calibration's angles, extrapolated beyond them): the largest field of view over which
  // it is monotonic, to 0.1 degree, with a warning; an error when that is under 60 % of the request.
  if (!problem.empty() && problem.find("monotonic") != std::string::npos) {
    double good = 0.0, bad = fov_deg;
    for (int i = 0; i < 40 && bad - good > 0.05; ++i) {
      const double mid = 0.5 * (good + bad);
      (build(mid)->validate().empty() ? good : bad) = mid;
    }
    const double clamped = std::floor(good * 10.0) / 10.0;
    if (clamped >= 0.6 * fov_deg) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "%s: %sfov_deg: the lens's image radius stops growing at %.1f deg off axis; field of "
                    "view clamped from %.1f to %.1f deg",
                    where.c_str(), field_prefix.c_str(), 0.5 * bad, fov_deg, clamped);
      warn(buf);
      cam = build(clamped);
      problem = cam->validate();
    }
  }
  if (!problem.empty()) throw InputError(where, field_prefix + "intrinsics", problem);
  return cam;
}

}  // namespace vilivo
