#include "vilivo/core/rig.h"
#include "vilivo/core/rig_yaml.h"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "vilivo/core/camera_factory.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/path_policy.h"
#include "vilivo/core/se3.h"
#include "vilivo/core/yaml_document.h"

namespace vilivo {

double VehicleParams::maxSteeringAngle() const { return max_steering_angle_deg * M_PI / 180.0; }

bool RigCamera::inBodyMask(const Eigen::Vector2d& px) const {
  // Even-odd rule: a ray to the right crosses the polygon's edges an odd number of times.
  bool inside = false;
  const size_t n = body_mask_px.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = body_mask_px[i];
    const Eigen::Vector2d& b = body_mask_px[j];
    if ((a.y() > px.y()) != (b.y() > px.y()) &&
        px.x() < (b.x() - a.x()) * (px.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

RigCamera RigCamera::scaled(double s) const {
  RigCamera out = *this;
  out.model = model->scaled(s);
  // The pixel-centre convention of CameraModel::scaled: (x + 0.5) * s' - 0.5, s' the width ratio.
  const double sx = static_cast<double>(out.model->width()) / model->width();
  for (Eigen::Vector2d& p : out.body_mask_px) p = (p.array() + 0.5) * sx - 0.5;
  return out;
}

const RigCamera* Rig::find(const std::string& camera_name) const {
  for (const auto& c : cameras)
    if (c.name == camera_name) return &c;
  return nullptr;
}

Rig Rig::scaled(double s) const {
  Rig out = *this;
  for (auto& c : out.cameras) c = c.scaled(s);
  return out;
}

namespace {

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& where, const std::string& field) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      throw InputError(yamlAt(where, kv.first), field.empty() ? "(key)" : field, "keys that are names",
                       "a list or map as a key");
    const std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(yamlAt(where, kv.first), field.empty() ? key : field + "." + key,
                       "one of the keys " + list, "unknown key '" + key + "'");
    }
  }
}

YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& where,
                    const std::string& field) {
  const YAML::Node n = map[key];
  if (!n) throw InputError(yamlAt(where, map), field + key, "a value", "nothing (missing)");
  return n;
}


std::vector<double> numbers(const YAML::Node& n, size_t count, const std::string& where,
                            const std::string& field) {
  if (!n.IsSequence() || n.size() != count)
    throw InputError(yamlAt(where, n), field, "a list of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i)
    v.push_back(yamlNumber(n[i], where, field + "[" + std::to_string(i) + "]"));
  return v;
}

double positive(const YAML::Node& map, const std::string& key, const std::string& where,
                const std::string& prefix) {
  const YAML::Node n = required(map, key, where, prefix);
  const double v = yamlNumber(n, where, prefix + key);
  if (!(v > 0.0)) throw InputError(yamlAt(where, n), prefix + key, "a positive number", std::to_string(v));
  return v;
}


}  // namespace

GroundHomography parseGroundHomographyFields(const YAML::Node& n, const std::string& where,
                                             const std::string& prefix) {
  GroundHomography g;
  const YAML::Node u = n["undistorted"];
  const std::set<std::string> ukeys{"fx", "fy", "cx", "cy"};
  checkYamlKeys(u, ukeys, ukeys, where, prefix + "undistorted.");
  const auto number = [&](const char* key) { return yamlNumber(u[key], where, prefix + "undistorted." + key); };
  g.K_u << number("fx"), 0, number("cx"), 0, number("fy"), number("cy"), 0, 0, 1;
  if (!(g.K_u(0, 0) > 0 && g.K_u(1, 1) > 0))
    throw InputError(yamlAt(where, u), prefix + "undistorted", "fx > 0 and fy > 0");
  const YAML::Node H = n["H_ground_from_undistorted"];
  const std::string hf = prefix + "H_ground_from_undistorted";
  if (!H.IsSequence() || H.size() != 3) throw InputError(yamlAt(where, H), hf, "3 rows of 3 numbers");
  for (int r = 0; r < 3; ++r) {
    if (!H[r].IsSequence() || H[r].size() != 3) throw InputError(yamlAt(where, H[r]), hf, "3 rows of 3 numbers");
    for (int k = 0; k < 3; ++k) g.H_ground_from_undistorted(r, k) = yamlNumber(H[r][k], where, hf);
  }
  const double det = g.H_ground_from_undistorted.determinant();
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    throw InputError(yamlAt(where, H), hf, "an invertible homography", "a singular matrix");
  return g;
}

namespace {

RigCamera parseCamera(const YAML::Node& n, size_t index, const std::string& where) {
  if (!n.IsMap())
    throw InputError(yamlAt(where, n), "cameras[" + std::to_string(index) + "]", "a map");
  RigCamera cam;
  const YAML::Node name = n["name"];
  if (!name || !name.IsScalar() || name.Scalar().empty())
    throw InputError(yamlAt(where, n), "cameras[" + std::to_string(index) + "].name",
                     "a camera name");
  cam.name = name.Scalar();
  // The name becomes the dataset's cameras/<name>/ folders.
  checkPathComponent(cam.name, yamlAt(where, n), "cameras[" + std::to_string(index) + "].name");
  const std::string prefix = "cameras[" + cam.name + "].";
  checkKeys(n, {"name", "model", "resolution", "fov_deg", "intrinsics", "T_B_C", "body_mask_px", "ground_homography"},
            where,
            "cameras[" + cam.name + "]");
  const YAML::Node model = required(n, "model", where, prefix);
  const std::vector<double> res = numbers(required(n, "resolution", where, prefix), 2, where,
                                          prefix + "resolution");
  if (res[0] != std::floor(res[0]) || res[1] != std::floor(res[1]) || res[0] < 1 || res[1] < 1)
    throw InputError(yamlAt(where, n["resolution"]), prefix + "resolution",
                     "two positive integers [width, height]");
  // Images are allocated from it: the same bound as --resolution.
  if (res[0] > kMaxImageSide || res[1] > kMaxImageSide) {
    char found[64];
    std::snprintf(found, sizeof found, "%.0f x %.0f", res[0], res[1]);  // no cast: the values may be huge
    throw InputError(yamlAt(where, n["resolution"]), prefix + "resolution",
                     "at most " + std::to_string(kMaxImageSide) + " x " + std::to_string(kMaxImageSide), found);
  }
  const double fov_deg = yamlNumber(required(n, "fov_deg", where, prefix), where, prefix + "fov_deg");
  const YAML::Node intr = required(n, "intrinsics", where, prefix);
  if (!intr.IsMap()) throw InputError(yamlAt(where, intr), prefix + "intrinsics", "a map of numbers");
  std::map<std::string, double> k;
  for (const auto& kv : intr) {
    if (!kv.first.IsScalar())
      throw InputError(yamlAt(where, kv.first), prefix + "intrinsics", "names as keys", "a list or map as a key");
    k[kv.first.Scalar()] = yamlNumber(kv.second, where, prefix + "intrinsics." + kv.first.Scalar());
  }
  if (!model.IsScalar()) throw InputError(yamlAt(where, model), prefix + "model", "a camera model name", "a list or map");
  cam.model = makeCameraModel(model.Scalar(), static_cast<int>(res[0]),
                              static_cast<int>(res[1]), fov_deg, k, yamlAt(where, intr), prefix);

  const YAML::Node T = required(n, "T_B_C", where, prefix);
  if (!T.IsMap()) throw InputError(yamlAt(where, T), prefix + "T_B_C", "a map with quaternion_xyzw and translation");
  checkKeys(T, {"quaternion_xyzw", "translation"}, where, prefix + "T_B_C");
  const std::vector<double> q = numbers(required(T, "quaternion_xyzw", where, prefix + "T_B_C."), 4,
                                        where, prefix + "T_B_C.quaternion_xyzw");
  const std::vector<double> t = numbers(required(T, "translation", where, prefix + "T_B_C."), 3,
                                        where, prefix + "T_B_C.translation");
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (std::abs(quat.norm() - 1.0) > 1e-4) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "norm %.6f", quat.norm());
    throw InputError(yamlAt(where, T["quaternion_xyzw"]), prefix + "T_B_C.quaternion_xyzw",
                     "a unit quaternion (norm within 1e-4 of 1)", buf);
  }
  // A camera on a car: within 100 m of B (a typing error in the units is caught here, not as a
  // surround view that sees nothing).
  if (Eigen::Vector3d(t[0], t[1], t[2]).norm() > 100.0)
    throw InputError(yamlAt(where, T["translation"]), prefix + "T_B_C.translation", "within 100 m of B");
  cam.T_B_C = makeIsometry(quat, Eigen::Vector3d(t[0], t[1], t[2]));
  if (const YAML::Node mask = n["body_mask_px"]) {
    const std::string field = prefix + "body_mask_px";
    if (!mask.IsSequence() || mask.size() < 3 || mask.size() > 1024)
      throw InputError(yamlAt(where, mask), field, "a polygon of 3 to 1024 [x, y] image points");
    const double w = cam.model->width(), h = cam.model->height();
    for (size_t i = 0; i < mask.size(); ++i) {
      const std::vector<double> p = numbers(mask[i], 2, where, field + "[" + std::to_string(i) + "]");
      if (p[0] < -0.5 * w || p[0] > 1.5 * w || p[1] < -0.5 * h || p[1] > 1.5 * h)
        throw InputError(yamlAt(where, mask[i]), field + "[" + std::to_string(i) + "]",
                         "a point on or near the image (pixels)", std::to_string(p[0]) + ", " + std::to_string(p[1]));
      cam.body_mask_px.emplace_back(p[0], p[1]);
    }
  }
  if (const YAML::Node gh = n["ground_homography"]) {
    const std::set<std::string> keys{"undistorted", "H_ground_from_undistorted"};
    checkYamlKeys(gh, keys, keys, where, prefix + "ground_homography.");
    cam.ground_homography = parseGroundHomographyFields(gh, where, prefix + "ground_homography.");
  }
  return cam;
}

}  // namespace

VehicleParams parseVehicle(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) throw InputError(yamlAt(where, n), "vehicle", "a map of vehicle dimensions");
  checkKeys(n, {"wheelbase", "track", "length", "width", "rear_overhang", "max_steering_angle_deg"},
            where, "vehicle");
  VehicleParams v;
  v.wheelbase = positive(n, "wheelbase", where, "vehicle.");
  v.track = positive(n, "track", where, "vehicle.");
  v.length = positive(n, "length", where, "vehicle.");
  v.width = positive(n, "width", where, "vehicle.");
  v.rear_overhang = yamlNumber(required(n, "rear_overhang", where, "vehicle."), where,
                           "vehicle.rear_overhang");
  v.max_steering_angle_deg = positive(n, "max_steering_angle_deg", where, "vehicle.");
  if (v.rear_overhang < 0.0 || v.rear_overhang + v.wheelbase > v.length)
    throw InputError(yamlAt(where, n["rear_overhang"]), "vehicle.rear_overhang",
                     "0 <= rear_overhang and rear_overhang + wheelbase <= length",
                     std::to_string(v.rear_overhang));
  if (v.track > v.width)
    throw InputError(yamlAt(where, n["track"]), "vehicle.track", "a track no wider than the vehicle",
                     std::to_string(v.track) + " > width " + std::to_string(v.width));
  if (!(v.max_steering_angle_deg < 90.0))
    throw InputError(yamlAt(where, n["max_steering_angle_deg"]), "vehicle.max_steering_angle_deg",
                     "an angle below 90 degrees", std::to_string(v.max_steering_angle_deg));
  return v;
}

Rig parseRig(const std::string& yaml_text, const std::string& where) {
  const YAML::Node root = loadYamlDocument(yaml_text, where);
  if (!root.IsMap()) throw InputError(where, "", "a YAML map with name, vehicle and cameras");
  Rig rig;
  try {
    checkKeys(root, {"name", "vehicle", "cameras"}, where, "");
    const YAML::Node name = required(root, "name", where, "");
    if (!name.IsScalar()) throw InputError(yamlAt(where, name), "name", "a rig name", "a list or map");
    rig.name = name.Scalar();
    rig.vehicle = parseVehicle(required(root, "vehicle", where, ""), where);
    const YAML::Node cams = required(root, "cameras", where, "");
    if (!cams.IsSequence() || cams.size() == 0)
      throw InputError(yamlAt(where, cams), "cameras", "a non-empty list of cameras");
    // Each camera costs a lens table and a share of the surround view's build.
    if (cams.size() > kMaxRigCameras)
      throw InputError(yamlAt(where, cams), "cameras", "at most " + std::to_string(kMaxRigCameras) + " cameras",
                       std::to_string(cams.size()));
    std::set<std::string> names;
    for (size_t i = 0; i < cams.size(); ++i) {
      RigCamera c = parseCamera(cams[i], i, where);
      if (!names.insert(c.name).second)
        throw InputError(yamlAt(where, cams[i]), "cameras[" + c.name + "].name",
                         "a name used by one camera only", "a second camera '" + c.name + "'");
      rig.cameras.push_back(std::move(c));
    }
  } catch (const YAML::Exception& e) {
    throw InputError(where + ":" + std::to_string(e.mark.line + 1), "", "a well-formed rig file",
                     e.msg);
  }
  return rig;
}

std::string readRigFile(const std::string& path) {
  // A rig is a few kilobytes; a file of megabytes is not one (and YAML would take long to say so).
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxRigFileBytes)
    throw InputError(path, "", "a rig file of at most " + std::to_string(kMaxRigFileBytes / 1024) + " KiB",
                     std::to_string(size / 1024) + " KiB");
  return readFile(path);
}

Rig loadRig(const std::string& path) { return parseRig(readRigFile(path), path); }

std::string formatRig(const Rig& rig) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment("ViLiVO rig file, see docs/rig-format.md");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << rig.name;
  const VehicleParams& v = rig.vehicle;
  out << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "wheelbase" << YAML::Value << v.wheelbase;
  out << YAML::Key << "track" << YAML::Value << v.track;
  out << YAML::Key << "length" << YAML::Value << v.length;
  out << YAML::Key << "width" << YAML::Value << v.width;
  out << YAML::Key << "rear_overhang" << YAML::Value << v.rear_overhang;
  out << YAML::Key << "max_steering_angle_deg" << YAML::Value << v.max_steering_angle_deg;
  out << YAML::EndMap;
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const RigCamera& c : rig.cameras) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << c.name;
    out << YAML::Key << "model" << YAML::Value << c.model->modelName();
    out << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << c.model->width() << c.model->height() << YAML::EndSeq;
    out << YAML::Key << "fov_deg" << YAML::Value << c.model->fovDeg();
    out << YAML::Key << "intrinsics" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, val] : c.model->params()) out << YAML::Key << k << YAML::Value << val;
    out << YAML::EndMap;
    const Eigen::Quaterniond q(c.T_B_C.linear());
    const Eigen::Vector3d& t = c.T_B_C.translation();
    out << YAML::Key << "T_B_C" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "quaternion_xyzw" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x()
        << q.y() << q.z() << q.w() << YAML::EndSeq;
    out << YAML::Key << "translation" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.x()
        << t.y() << t.z() << YAML::EndSeq;
    out << YAML::EndMap;
    if (!c.body_mask_px.empty()) {
      out << YAML::Key << "body_mask_px" << YAML::Value << YAML::BeginSeq;
      for (const Eigen::Vector2d& p : c.body_mask_px)
        out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
      out << YAML::EndSeq;
    }
    if (c.ground_homography) {
      const Eigen::Matrix3d& K = c.ground_homography->K_u;
      const Eigen::Matrix3d& H = c.ground_homography->H_ground_from_undistorted;
      out << YAML::Key << "ground_homography" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "undistorted" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "fx"
          << YAML::Value << K(0, 0) << YAML::Key << "fy" << YAML::Value << K(1, 1) << YAML::Key << "cx"
          << YAML::Value << K(0, 2) << YAML::Key << "cy" << YAML::Value << K(1, 2) << YAML::EndMap;
      out << YAML::Key << "H_ground_from_undistorted" << YAML::Value << YAML::BeginSeq;
      for (int r = 0; r < 3; ++r)
        out << YAML::Flow << YAML::BeginSeq << H(r, 0) << H(r, 1) << H(r, 2) << YAML::EndSeq;
      out << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void saveRig(const std::string& path, const Rig& rig) { writeFileAtomic(path, formatRig(rig)); }

}  // namespace vilivo
