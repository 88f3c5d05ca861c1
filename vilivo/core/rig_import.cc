#include "vilivo/core/rig_import.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "vilivo/core/camera_factory.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/se3.h"
#include "vilivo/core/yaml_document.h"

namespace vilivo {

namespace {

using json = nlohmann::json;

const json& member(const json& j, const char* key, const std::string& path,
                   const std::string& field) {
  if (!j.is_object() || !j.contains(key))
    throw InputError(path, field + key, "a value", "nothing (missing)");
  return j.at(key);
}

double jnumber(const json& j, const char* key, const std::string& path, const std::string& field) {
  const json& v = member(j, key, path, field);
  if (!v.is_number()) throw InputError(path, field + key, "a number", v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(path, field + key, "a finite number", v.dump());
  return d;
}

std::vector<double> jnumbers(const json& j, const char* key, size_t n, const std::string& path,
                             const std::string& field) {
  const json& v = member(j, key, path, field);
  if (!v.is_array() || v.size() != n)
    throw InputError(path, field + key, "a list of " + std::to_string(n) + " numbers", v.dump());
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number()) throw InputError(path, field + key, "numbers", x.dump());
    out.push_back(x.get<double>());
  }
  return out;
}

Eigen::Isometry3d checkedPose(const std::vector<double>& q, const std::vector<double>& t,
                              const std::string& path, const std::string& field) {
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-4)
    throw InputError(path, field, "a unit quaternion (norm within 1e-4 of 1)",
                     "norm " + std::to_string(quat.norm()));
  return makeIsometry(quat, Eigen::Vector3d(t[0], t[1], t[2]));
}

Eigen::Isometry3d yamlMatrix(const YAML::Node& n, const std::string& where,
                             const std::string& field) {
  if (!n.IsSequence() || n.size() != 4)
    throw InputError(where, field, "a 4x4 matrix (four rows of four numbers)");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    if (!n[r].IsSequence() || n[r].size() != 4)
      throw InputError(where, field, "a 4x4 matrix (four rows of four numbers)");
    for (int c = 0; c < 4; ++c) M(r, c) = n[r][c].as<double>();
  }
  if (!M.allFinite()) throw InputError(where, field, "finite numbers");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0.0 ||
      (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(where, field, "a rigid transformation (orthonormal rotation, last row 0 0 0 1)");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

std::vector<double> yamlNumbers(const YAML::Node& n, size_t count, const std::string& where,
                                const std::string& field) {
  if (!n || !n.IsSequence() || n.size() != count)
    throw InputError(where, field, "a list of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i) v.push_back(n[i].as<double>());
  return v;
}

}  // namespace

RigCamera importWoodScapeCamera(const std::string& path, double fov_deg) {
  json j;
  try {
    j = json::parse(readFile(path));
  } catch (const json::exception& e) {  // parse errors, and numbers beyond a double
    throw InputError(path, "", "valid JSON", e.what());
  }
  RigCamera cam;
  const json& name = member(j, "name", path, "");
  if (!name.is_string()) throw InputError(path, "name", "a string such as FV", name.dump());
  static const std::map<std::string, std::string> kNames = {
      {"FV", "front"}, {"RV", "rear"}, {"MVL", "left"}, {"MVR", "right"}};
  const auto it = kNames.find(name.get<std::string>());
  cam.name = it != kNames.end() ? it->second : name.get<std::string>();

  const json& intr = member(j, "intrinsic", path, "");
  const json& model = member(intr, "model", path, "intrinsic.");
  if (!model.is_string() || model.get<std::string>() != "radial_poly")
    throw InputError(path, "intrinsic.model", "radial_poly", model.dump());
  if (intr.contains("poly_order") && intr["poly_order"] != 4)
    throw InputError(path, "intrinsic.poly_order", "4", intr["poly_order"].dump());
  const double w = jnumber(intr, "width", path, "intrinsic.");
  const double h = jnumber(intr, "height", path, "intrinsic.");
  std::map<std::string, double> k;
  for (const char* key : {"k1", "k2", "k3", "k4", "cx_offset", "cy_offset", "aspect_ratio"})
    k[key] = jnumber(intr, key, path, "intrinsic.");
  cam.model = makeCameraModel("radial_poly", static_cast<int>(w), static_cast<int>(h), fov_deg, k,
                              path, "");

  const json& ext = member(j, "extrinsic", path, "");
  cam.T_B_C = checkedPose(jnumbers(ext, "quaternion", 4, path, "extrinsic."),
                          jnumbers(ext, "translation", 3, path, "extrinsic."), path,
                          "extrinsic.quaternion");
  return cam;
}

std::vector<RigCamera> importKalibrCamchain(const std::string& path,
                                            const Eigen::Isometry3d& T_B_I, double fov_deg,
                                            const std::vector<std::string>& names) {
  const YAML::Node root = loadYamlDocument(readFile(path), path);
  if (!root.IsMap()) throw InputError(path, "", "a Kalibr camchain (a map cam0, cam1, ...)");
  std::vector<RigCamera> out;
  Eigen::Isometry3d T_C0_Cprev = Eigen::Isometry3d::Identity();  // for the T_cn_cnm1 chain
  for (int i = 0;; ++i) {
    const std::string key = "cam" + std::to_string(i);
    const YAML::Node c = root[key];
    if (!c) break;
    try {
      const std::string cm = c["camera_model"] ? c["camera_model"].as<std::string>() : "";
      const std::string dm =
          c["distortion_model"] ? c["distortion_model"].as<std::string>() : "none";
      const std::vector<double> res = yamlNumbers(c["resolution"], 2, path, key + ".resolution");
      std::string model;
      std::map<std::string, double> k;
      if (cm == "pinhole") {
        const auto in = yamlNumbers(c["intrinsics"], 4, path, key + ".intrinsics");
        k = {{"fx", in[0]}, {"fy", in[1]}, {"cx", in[2]}, {"cy", in[3]}};
        if (dm == "equidistant") {
          const auto d = yamlNumbers(c["distortion_coeffs"], 4, path, key + ".distortion_coeffs");
          model = "kannala_brandt";
          k["k1"] = d[0];
          k["k2"] = d[1];
          k["k3"] = d[2];
          k["k4"] = d[3];
        } else if (dm == "none") {
          model = "pinhole";
        } else {
          throw InputError(path, key + ".distortion_model", "equidistant or none", dm);
        }
      } else if (cm == "ds") {
        if (dm != "none") throw InputError(path, key + ".distortion_model", "none for ds", dm);
        const auto in = yamlNumbers(c["intrinsics"], 6, path, key + ".intrinsics");
        model = "double_sphere";
        k = {{"xi", in[0]}, {"alpha", in[1]}, {"fx", in[2]}, {"fy", in[3]}, {"cx", in[4]}, {"cy", in[5]}};
      } else {
        throw InputError(path, key + ".camera_model", "pinhole or ds", "'" + cm + "'");
      }
      RigCamera cam;
      cam.name = i < static_cast<int>(names.size()) ? names[i] : key;
      const double fov = model == "pinhole" ? std::min(fov_deg, 179.0) : fov_deg;
      cam.model = makeCameraModel(model, static_cast<int>(res[0]), static_cast<int>(res[1]), fov, k,
                                  path, key + ".");
      if (c["T_cam_imu"]) {
        const Eigen::Isometry3d T_C_I = yamlMatrix(c["T_cam_imu"], path, key + ".T_cam_imu");
        cam.T_B_C = T_B_I * T_C_I.inverse();
      } else if (i == 0) {
        cam.T_B_C = T_B_I;
      } else {
        if (!c["T_cn_cnm1"])
          throw InputError(path, key + ".T_cn_cnm1", "T_cam_imu or T_cn_cnm1", "neither");
        const Eigen::Isometry3d T_Cn_Cprev = yamlMatrix(c["T_cn_cnm1"], path, key + ".T_cn_cnm1");
        T_C0_Cprev = T_C0_Cprev * T_Cn_Cprev.inverse();
        cam.T_B_C = T_B_I * T_C0_Cprev;
      }
      out.push_back(std::move(cam));
    } catch (const YAML::Exception& e) {
      throw InputError(path + ":" + std::to_string(e.mark.line + 1), key, "a Kalibr camera entry",
                       e.msg);
    }
  }
  if (out.empty()) throw InputError(path, "cam0", "at least one camera", "none");
  return out;
}

std::string formatKalibrCamchain(const Rig& rig, const Eigen::Isometry3d& T_B_I) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::BeginMap;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    const CameraParams p = c.model->params();
    std::map<std::string, double> k(p.begin(), p.end());
    out << YAML::Key << "cam" + std::to_string(i) << YAML::Value << YAML::BeginMap;
    const Eigen::Matrix4d T_C_I = (c.T_B_C.inverse() * T_B_I).matrix();
    out << YAML::Key << "T_cam_imu" << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < 4; ++r)
      out << YAML::Flow << YAML::BeginSeq << T_C_I(r, 0) << T_C_I(r, 1) << T_C_I(r, 2)
          << T_C_I(r, 3) << YAML::EndSeq;
    out << YAML::EndSeq;
    const std::string m = c.model->modelName();
    if (m == "double_sphere") {
      out << YAML::Key << "camera_model" << YAML::Value << "ds";
      out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << k["xi"]
          << k["alpha"] << k["fx"] << k["fy"] << k["cx"] << k["cy"] << YAML::EndSeq;
      out << YAML::Key << "distortion_model" << YAML::Value << "none";
      out << YAML::Key << "distortion_coeffs" << YAML::Value << YAML::Flow << YAML::BeginSeq
          << YAML::EndSeq;
    } else if (m == "kannala_brandt" || m == "pinhole") {
      out << YAML::Key << "camera_model" << YAML::Value << "pinhole";
      out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << k["fx"]
          << k["fy"] << k["cx"] << k["cy"] << YAML::EndSeq;
      out << YAML::Key << "distortion_model" << YAML::Value
          << (m == "pinhole" ? "none" : "equidistant");
      out << YAML::Key << "distortion_coeffs" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      if (m == "kannala_brandt") out << k["k1"] << k["k2"] << k["k3"] << k["k4"];
      out << YAML::EndSeq;
    } else {
      throw InputError(rig.name, "cameras[" + c.name + "].model",
                       "a model Kalibr knows (kannala_brandt, pinhole, double_sphere)", m);
    }
    out << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << c.model->width() << c.model->height() << YAML::EndSeq;
    out << YAML::Key << "rostopic" << YAML::Value << "/" + c.name + "/image_raw";
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace vilivo
