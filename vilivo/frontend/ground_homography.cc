#include "vilivo/frontend/ground_homography.h"
#include "vilivo/core/rig_yaml.h"

#include <yaml-cpp/yaml.h>

#include <opencv2/calib3d.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "vilivo/core/camera_factory.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/warnings.h"
#include "vilivo/core/yaml_document.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {

namespace {

std::string fieldOf(const std::string& camera) {
  return "cameras[" + camera + "].H_ground_from_undistorted";
}

std::string str(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os.precision(6);
  os << "[";
  for (int r = 0; r < m.rows(); ++r) {
    os << (r ? "; " : "");
    for (int c = 0; c < m.cols(); ++c) os << (c ? " " : "") << m(r, c);
  }
  os << "]";
  return os.str();
}

}  // namespace

Eigen::Matrix3d groundHomography(const Eigen::Matrix3d& K_u, const Eigen::Isometry3d& T_B_C) {
  const Eigen::Isometry3d T_C_B = T_B_C.inverse();
  Eigen::Matrix3d A;
  A.col(0) = T_C_B.linear().col(0);
  A.col(1) = T_C_B.linear().col(1);
  A.col(2) = T_C_B.translation();
  Eigen::Matrix3d H = (K_u * A).inverse();
  if (std::abs(H(2, 2)) > 1e-12) H /= H(2, 2);
  return H;
}

Eigen::Isometry3d extrinsicsFromGroundHomography(const Eigen::Matrix3d& K_u,
                                                 const Eigen::Matrix3d& H,
                                                 const std::string& where,
                                                 const std::string& camera) {
  const std::string field = fieldOf(camera);
  if (!H.allFinite() || !K_u.allFinite())
    throw InputError(where, field, "finite numbers", str(H));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_h(H);
  const Eigen::Vector3d sv = svd_h.singularValues();
  if (!(sv(2) > 1e-12 * sv(0)))
    throw InputError(where, field, "an invertible homography", "singular values " + str(sv.transpose()));
  const Eigen::Matrix3d M = K_u.inverse() * H.inverse();
  const Eigen::Vector3d m1 = M.col(0), m2 = M.col(1), m3 = M.col(2);
  const double n1 = m1.norm(), n2 = m2.norm();
  const double ratio = n1 / n2, cosang = m1.dot(m2) / (n1 * n2);
  if (std::abs(ratio - 1.0) > kMaxHomographySkew || std::abs(cosang) > kMaxHomographySkew) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "columns of K_u^-1 H^-1 with norm ratio %.4f and cosine %.4f", ratio, cosang);
    throw InputError(where, field,
                     "a homography from the undistorted image to the ground plane of B (the "
                     "first two columns of K_u^-1 H^-1 orthogonal and of equal norm)",
                     buf);
  }
  const double lambda = 0.5 * (n1 + n2);
  Eigen::Matrix3d R_C_B;
  for (const double s : {1.0, -1.0}) {
    const Eigen::Vector3d r1 = s * m1 / lambda, r2 = s * m2 / lambda;
    R_C_B.col(0) = r1;
    R_C_B.col(1) = r2;
    R_C_B.col(2) = r1.cross(r2);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R_C_B, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
    if (R.determinant() < 0) {
      Eigen::Matrix3d U = svd.matrixU();
      U.col(2) *= -1.0;
      R = U * svd.matrixV().transpose();
    }
    const Eigen::Vector3d t_C_B = s * m3 / lambda;
    Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();
    T_B_C.linear() = R.transpose();
    T_B_C.translation() = -R.transpose() * t_C_B;
    const double height = T_B_C.translation().z();
    if (height > 0.0) {
      if (height > 10.0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "a camera %.3f m above the ground", height);
        throw InputError(where, field, "a camera mounted on a car (at most 10 m above the ground)",
                         buf);
      }
      return T_B_C;
    }
  }
  throw InputError(where, field, "a camera above the ground plane", "a camera on the ground");
}

GroundPoseFit fitExtrinsicsToGroundHomography(const CameraModel& lens, const Eigen::Matrix3d& K_u,
                                              const Eigen::Matrix3d& H, const std::string& where,
                                              const std::string& camera, double max_range_m,
                                              const std::vector<Eigen::Vector2d>& region) {
  // Inside a convex polygon of either winding: the same side of every edge.
  const auto inside = [&](const Eigen::Vector2d& p) {
    if (region.size() < 3) return true;
    int sign = 0;
    for (size_t i = 0; i < region.size(); ++i) {
      const Eigen::Vector2d a = region[i], b = region[(i + 1) % region.size()];
      const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
      const int s = cross > 0 ? 1 : cross < 0 ? -1 : 0;
      if (s != 0 && sign != 0 && s != sign) return false;
      if (s != 0) sign = s;
    }
    return true;
  };
  GroundPoseFit fit;
  const Eigen::Isometry3d start = extrinsicsFromGroundHomography(K_u, H, where, camera);
  {
    const Eigen::Matrix3d M = K_u.inverse() * H.inverse();
    fit.norm_ratio = M.col(0).norm() / M.col(1).norm();
    fit.cosine = M.col(0).dot(M.col(1)) / (M.col(0).norm() * M.col(1).norm());
  }
  // The homography's ground points: a grid of undistorted pixels over the lens's image size whose
  // rays the lens sees and which meet the ground (by the starting pose) within range.
  const Eigen::Matrix3d K_inv = K_u.inverse();
  const Eigen::Vector3d c_B = start.translation();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<Eigen::Vector3d> rays_C;
  const int steps = 48;
  for (int j = 0; j <= steps; ++j)
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector3d u((lens.width() - 1.0) * i / steps, (lens.height() - 1.0) * j / steps, 1.0);
      const Eigen::Vector3d ray_C = K_inv * u;
      Eigen::Vector2d px;
      if (!lens.project(ray_C, &px) || !lens.isValidPixel(px)) continue;
      if (!((start.linear() * ray_C).z() < 0.0)) continue;  // above the horizon
      const Eigen::Vector3d g = H * u;
      if (!(std::abs(g.z()) > 1e-12)) continue;
      const Eigen::Vector2d p_B = g.head<2>() / g.z();
      if (!p_B.allFinite() || (p_B - c_B.head<2>()).norm() > max_range_m || !inside(p_B)) continue;
      object.emplace_back(p_B.x(), p_B.y(), 0.0);
      image.emplace_back(u.x(), u.y());
      rays_C.push_back(ray_C);
    }
  const std::string field = fieldOf(camera);
  if (object.size() < 20)
    throw InputError(where, field, "a homography that maps at least 20 of the lens's pixels onto the ground within " +
                                       std::to_string(static_cast<int>(max_range_m)) + " m of the camera",
                     std::to_string(object.size()));
  // Levenberg-Marquardt from the decomposition (T_C_B as Rodrigues vector and translation).
  const Eigen::Isometry3d start_C_B = start.inverse();
  cv::Mat K(3, 3, CV_64F), R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int q = 0; q < 3; ++q) {
      K.at<double>(r, q) = K_u(r, q);
      R.at<double>(r, q) = start_C_B.linear()(r, q);
    }
    tvec.at<double>(r) = start_C_B.translation()(r);
  }
  cv::Rodrigues(R, rvec);
  cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, /*useExtrinsicGuess=*/true, cv::SOLVEPNP_ITERATIVE);
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T_C_B = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int q = 0; q < 3; ++q) T_C_B.linear()(r, q) = R.at<double>(r, q);
    T_C_B.translation()(r) = tvec.at<double>(r);
  }
  fit.T_B_C = T_C_B.inverse();
  fit.points = object.size();
  // The residuals: on the ground (the pose's ray against H's point) and in the image.
  double sum_ground = 0.0, sum_image = 0.0;
  const Eigen::Vector3d c = fit.T_B_C.translation();
  for (size_t k = 0; k < object.size(); ++k) {
    const Eigen::Vector2d p_B(object[k].x, object[k].y);
    const Eigen::Vector3d d = fit.T_B_C.linear() * rays_C[k];
    double e = max_range_m * 10.0;  // a ray that no longer meets the ground: far off
    if (d.z() < 0.0) e = (c.head<2>() + (-c.z() / d.z()) * d.head<2>() - p_B).norm();
    sum_ground += e * e;
    fit.ground_max_m = std::max(fit.ground_max_m, e);
    const Eigen::Vector3d q = K_u * (T_C_B * Eigen::Vector3d(p_B.x(), p_B.y(), 0.0));
    sum_image += (q.head<2>() / q.z() - Eigen::Vector2d(image[k].x, image[k].y)).squaredNorm();
  }
  fit.ground_rms_m = std::sqrt(sum_ground / object.size());
  fit.image_rms_px = std::sqrt(sum_image / object.size());
  if (!(fit.ground_rms_m <= kGroundFitMaxM) || !(fit.T_B_C.translation().z() > 0.0)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "a ground residual of %.1f cm RMS (camera %.3f m above the ground)",
                  100.0 * fit.ground_rms_m, fit.T_B_C.translation().z());
    throw InputError(where, field, "a homography some camera pose explains (residual under 1 m)", buf);
  }
  return fit;
}

Rig rigFromGroundHomographies(const GroundHomographyCalibration& calib, const std::string& where,
                              std::vector<GroundPoseFit>* fits) {
  Rig rig;
  rig.name = calib.name;
  rig.vehicle = calib.vehicle;
  for (const GroundHomographyCamera& c : calib.cameras) {
    RigCamera rc;
    rc.name = c.name;
    rc.model = c.model;
    const GroundPoseFit fit =
        fitExtrinsicsToGroundHomography(*c.model, c.K_u, c.H_ground_from_undistorted, where, c.name, 8.0,
                                        c.ground_region_B);
    rc.T_B_C = fit.T_B_C;
    rc.ground_homography = GroundHomography{c.K_u, c.H_ground_from_undistorted};
    if (fit.ground_rms_m > kGroundFitWarnM) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "%s: %s: the nearest camera pose explains the homography to %.1f cm RMS on the ground "
                    "(max %.1f cm, over %zu points; bound %.0f cm): the surround view from the extrinsics will be "
                    "off by about that (--ground-mapping homography maps the ground through the homography itself)",
                    where.c_str(), fieldOf(c.name).c_str(), 100.0 * fit.ground_rms_m, 100.0 * fit.ground_max_m,
                    fit.points, 100.0 * kGroundFitWarnM);
      warn(buf);
    }
    if (fits) fits->push_back(fit);
    rig.cameras.push_back(rc);
  }
  requireSurroundCameras(rig, where);
  return rig;
}

// ---------------------------------------------------------------------------------------------
// The file format.

GroundHomographyCalibration parseGroundHomographyCalibration(const std::string& text,
                                                             const std::string& where) {
  const YAML::Node root = loadYamlDocument(text, where);
  checkYamlKeys(root, {"name", "vehicle", "cameras"}, {"vehicle", "cameras"}, where, "");
  GroundHomographyCalibration calib;
  calib.name = root["name"] ? root["name"].as<std::string>() : "ground-homography";
  const YAML::Node v = root["vehicle"];
  const std::set<std::string> vkeys{"wheelbase", "track", "length", "width", "rear_overhang",
                                    "max_steering_angle_deg"};
  checkYamlKeys(v, vkeys, vkeys, where, "vehicle.");
  VehicleParams& vp = calib.vehicle;
  vp.wheelbase = yamlNumber(v["wheelbase"], where, "vehicle.wheelbase");
  vp.track = yamlNumber(v["track"], where, "vehicle.track");
  vp.length = yamlNumber(v["length"], where, "vehicle.length");
  vp.width = yamlNumber(v["width"], where, "vehicle.width");
  vp.rear_overhang = yamlNumber(v["rear_overhang"], where, "vehicle.rear_overhang");
  vp.max_steering_angle_deg =
      yamlNumber(v["max_steering_angle_deg"], where, "vehicle.max_steering_angle_deg");
  if (!(vp.length > 0 && vp.width > 0 && vp.wheelbase > 0 && vp.rear_overhang >= 0 &&
        vp.rear_overhang < vp.length))
    throw InputError(yamlAt(where, v), "vehicle", "positive dimensions, 0 <= rear_overhang < length");

  const YAML::Node cams = root["cameras"];
  if (!cams.IsSequence()) throw InputError(yamlAt(where, cams), "cameras", "a list of cameras");
  if (cams.size() > kMaxRigCameras)
    throw InputError(yamlAt(where, cams), "cameras", "at most " + std::to_string(kMaxRigCameras) + " cameras",
                     std::to_string(cams.size()));
  std::set<std::string> names;
  for (const YAML::Node& c : cams) {
    const std::set<std::string> ckeys{"name", "model", "resolution", "fov_deg", "intrinsics",
                                      "undistorted", "H_ground_from_undistorted", "ground_region_B"};
    GroundHomographyCamera gc;
    gc.name = c.IsMap() && c["name"] && c["name"].IsScalar() ? c["name"].as<std::string>() : "";
    const std::string p = "cameras[" + gc.name + "].";
    std::set<std::string> required = ckeys;
    required.erase("ground_region_B");
    checkYamlKeys(c, ckeys, required, where, p);
    if (!names.insert(gc.name).second)
      throw InputError(yamlAt(where, c), p + "name", "a unique camera name", "a second '" + gc.name + "'");
    const YAML::Node res = c["resolution"];
    if (!res.IsSequence() || res.size() != 2)
      throw InputError(yamlAt(where, res), p + "resolution", "[width, height]");
    const double w = yamlNumber(res[0], where, p + "resolution"), h = yamlNumber(res[1], where, p + "resolution");
    if (w < 2 || h < 2 || w != std::floor(w) || h != std::floor(h))
      throw InputError(yamlAt(where, res), p + "resolution", "two integers >= 2");
    std::map<std::string, double> intr;
    if (!c["intrinsics"].IsMap()) throw InputError(yamlAt(where, c["intrinsics"]), p + "intrinsics", "a map");
    for (const auto& kv : c["intrinsics"])
      intr[kv.first.as<std::string>()] =
          yamlNumber(kv.second, where, p + "intrinsics." + kv.first.as<std::string>());
    gc.model = makeCameraModel(c["model"].as<std::string>(), static_cast<int>(w), static_cast<int>(h),
                               yamlNumber(c["fov_deg"], where, p + "fov_deg"), intr, yamlAt(where, c), p);
    const GroundHomography g = parseGroundHomographyFields(c, where, p);
    gc.K_u = g.K_u;
    gc.H_ground_from_undistorted = g.H_ground_from_undistorted;
    if (const YAML::Node region = c["ground_region_B"]) {
      const std::string rf = p + "ground_region_B";
      if (!region.IsSequence() || region.size() < 3 || region.size() > 64)
        throw InputError(yamlAt(where, region), rf, "a convex polygon of 3 to 64 [x, y] points in metres");
      for (const YAML::Node& pt : region) {
        if (!pt.IsSequence() || pt.size() != 2) throw InputError(yamlAt(where, pt), rf, "[x, y] points");
        gc.ground_region_B.emplace_back(yamlNumber(pt[0], where, rf), yamlNumber(pt[1], where, rf));
      }
    }
    calib.cameras.push_back(gc);
  }
  return calib;
}

std::string formatGroundHomographyCalibration(const GroundHomographyCalibration& calib) {
  std::ostringstream os;
  os.precision(17);
  const VehicleParams& v = calib.vehicle;
  os << "# Ground-homography calibration (docs/frontend.md).\n";
  os << "name: " << calib.name << "\n";
  os << "vehicle:\n  wheelbase: " << v.wheelbase << "\n  track: " << v.track
     << "\n  length: " << v.length << "\n  width: " << v.width
     << "\n  rear_overhang: " << v.rear_overhang
     << "\n  max_steering_angle_deg: " << v.max_steering_angle_deg << "\ncameras:\n";
  for (const GroundHomographyCamera& c : calib.cameras) {
    os << "  - name: " << c.name << "\n    model: " << c.model->modelName()
       << "\n    resolution: [" << c.model->width() << ", " << c.model->height()
       << "]\n    fov_deg: " << c.model->fovDeg() << "\n    intrinsics: {";
    bool first = true;
    for (const auto& [k, val] : c.model->params()) {
      os << (first ? "" : ", ") << k << ": " << val;
      first = false;
    }
    os << "}\n    undistorted: {fx: " << c.K_u(0, 0) << ", fy: " << c.K_u(1, 1)
       << ", cx: " << c.K_u(0, 2) << ", cy: " << c.K_u(1, 2) << "}\n";
    os << "    H_ground_from_undistorted:\n";
    for (int r = 0; r < 3; ++r)
      os << "      - [" << c.H_ground_from_undistorted(r, 0) << ", "
         << c.H_ground_from_undistorted(r, 1) << ", " << c.H_ground_from_undistorted(r, 2) << "]\n";
    if (!c.ground_region_B.empty()) {
      os << "    ground_region_B:\n";
      for (const Eigen::Vector2d& q : c.ground_region_B) os << "      - [" << q.x() << ", " << q.y() << "]\n";
    }
  }
  return os.str();
}

Rig loadCalibration(const std::string& path) {
  const std::string text = readRigFile(path);
  // A ground-homography file's cameras have H_ground_from_undistorted of their own; a rig file's
  // have T_B_C (and maybe a ground_homography block).
  const YAML::Node root = loadYamlDocument(text, path);
  const YAML::Node cams = root.IsMap() ? root["cameras"] : YAML::Node();
  if (cams.IsSequence() && cams.size() > 0 && cams[0].IsMap() && cams[0]["H_ground_from_undistorted"])
    return rigFromGroundHomographies(parseGroundHomographyCalibration(text, path), path);
  return parseRig(text, path);
}

Rig loadSurroundCalibration(const std::string& path) {
  Rig rig = loadCalibration(path);
  requireSurroundCameras(rig, path);
  return rig;
}

}  // namespace vilivo
