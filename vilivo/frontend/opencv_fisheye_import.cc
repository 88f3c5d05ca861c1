#include "vilivo/frontend/opencv_fisheye_import.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "vilivo/core/camera_factory.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/rig_yaml.h"
#include "vilivo/core/yaml_document.h"

namespace vilivo {

namespace {

// Every key known, and every key there but the optional ones.
void checkKeys(const YAML::Node& map, const std::set<std::string>& keys, const std::string& where,
               const std::string& prefix, const std::set<std::string>& optional = {}) {
  std::set<std::string> required;
  for (const std::string& k : keys)
    if (!optional.count(k)) required.insert(k);
  checkYamlKeys(map, keys, required, where, prefix);
}

int pixels(const YAML::Node& n, const std::string& where, const std::string& field, int lo, int hi) {
  const double v = yamlNumber(n, where, field);
  if (v != std::floor(v) || v < lo || v > hi)
    throw InputError(yamlAt(where, n), field, "an integer in " + std::to_string(lo) + ".." + std::to_string(hi), n.Scalar());
  return static_cast<int>(v);
}

Eigen::Vector2d pair(const YAML::Node& n, const std::string& where, const std::string& field) {
  if (!n.IsSequence() || n.size() != 2) throw InputError(yamlAt(where, n), field, "[x, y]");
  return {yamlNumber(n[0], where, field + "[0]"), yamlNumber(n[1], where, field + "[1]")};
}

}  // namespace

const BirdsEyeLayout::Camera* BirdsEyeLayout::find(const std::string& name) const {
  for (const Camera& c : cameras)
    if (c.name == name) return &c;
  return nullptr;
}

BirdsEyeLayout parseBirdsEyeLayout(const std::string& text, const std::string& where) {
  const YAML::Node root = loadYamlDocument(text, where);
  checkKeys(root, {"m_per_px", "size_px", "car_px", "cameras", "vehicle"}, where, "", {"vehicle"});
  BirdsEyeLayout l;
  if (root["vehicle"]) l.vehicle = parseVehicle(root["vehicle"], where);
  l.m_per_px = yamlNumber(root["m_per_px"], where, "m_per_px");
  if (!(l.m_per_px > 1e-4 && l.m_per_px < 1.0))
    throw InputError(yamlAt(where, root["m_per_px"]), "m_per_px", "a scale between 0.0001 and 1 metre a pixel");
  const YAML::Node size = root["size_px"];
  if (!size.IsSequence() || size.size() != 2) throw InputError(yamlAt(where, size), "size_px", "[width, height]");
  l.width_px = pixels(size[0], where, "size_px[0]", 2, 100000);
  l.height_px = pixels(size[1], where, "size_px[1]", 2, 100000);
  const YAML::Node car = root["car_px"];
  checkKeys(car, {"left", "right", "top", "bottom"}, where, "car_px.");
  l.car_left = pixels(car["left"], where, "car_px.left", 0, l.width_px);
  l.car_right = pixels(car["right"], where, "car_px.right", 0, l.width_px);
  l.car_top = pixels(car["top"], where, "car_px.top", 0, l.height_px);
  l.car_bottom = pixels(car["bottom"], where, "car_px.bottom", 0, l.height_px);
  if (!(l.car_left < l.car_right && l.car_top < l.car_bottom))
    throw InputError(yamlAt(where, car), "car_px", "left < right and top < bottom");
  const YAML::Node cams = root["cameras"];
  if (!cams.IsMap() || cams.size() == 0) throw InputError(yamlAt(where, cams), "cameras", "a map of camera names");
  for (const auto& kv : cams) {
    if (!kv.first.IsScalar()) throw InputError(yamlAt(where, kv.first), "cameras", "camera names as keys");
    BirdsEyeLayout::Camera c;
    c.name = kv.first.as<std::string>();
    const std::string p = "cameras." + c.name + ".";
    checkKeys(kv.second, {"projected_size_px", "placement", "offset_px"}, where, p);
    const YAML::Node ps = kv.second["projected_size_px"];
    if (!ps.IsSequence() || ps.size() != 2) throw InputError(yamlAt(where, ps), p + "projected_size_px", "[width, height]");
    c.width_px = pixels(ps[0], where, p + "projected_size_px[0]", 2, 100000);
    c.height_px = pixels(ps[1], where, p + "projected_size_px[1]", 2, 100000);
    const YAML::Node pl = kv.second["placement"];
    const std::string placement = pl.IsScalar() ? pl.Scalar() : "";
    if (placement == "as_is") c.placement = LayoutPlacement::kAsIs;
    else if (placement == "rotate_180") c.placement = LayoutPlacement::kRotate180;
    else if (placement == "transpose_flip_rows") c.placement = LayoutPlacement::kTransposeFlipRows;
    else if (placement == "transpose_flip_columns") c.placement = LayoutPlacement::kTransposeFlipColumns;
    else
      throw InputError(yamlAt(where, pl), p + "placement",
                       "as_is, rotate_180, transpose_flip_rows or transpose_flip_columns", "'" + placement + "'");
    c.offset_px = pair(kv.second["offset_px"], where, p + "offset_px");
    l.cameras.push_back(c);
  }
  return l;
}

Eigen::Matrix3d layoutFromProjected(const BirdsEyeLayout::Camera& c) {
  const double W = c.width_px, H = c.height_px;
  Eigen::Matrix3d L;
  switch (c.placement) {
    case LayoutPlacement::kAsIs: L << 1, 0, 0, 0, 1, 0, 0, 0, 1; break;
    case LayoutPlacement::kRotate180: L << -1, 0, W - 1, 0, -1, H - 1, 0, 0, 1; break;
    case LayoutPlacement::kTransposeFlipRows: L << 0, 1, 0, -1, 0, W - 1, 0, 0, 1; break;
    case LayoutPlacement::kTransposeFlipColumns: L << 0, -1, H - 1, 1, 0, 0, 0, 0, 1; break;
  }
  L(0, 2) += c.offset_px.x();
  L(1, 2) += c.offset_px.y();
  return L;
}

Eigen::Matrix3d groundFromLayout(const BirdsEyeLayout& l, const VehicleParams& v) {
  const double X_c = 0.5 * (l.car_left + l.car_right - 1), Y_c = 0.5 * (l.car_top + l.car_bottom - 1);
  const double x_c = 0.5 * v.length - v.rear_overhang;  // the footprint's centre in B
  const double s = l.m_per_px;
  Eigen::Matrix3d G;
  G << 0, -s, x_c + s * Y_c,  //
      -s, 0, s * X_c,         //
      0, 0, 1;
  return G;
}

namespace {

// One `!!opencv-matrix` (rows, cols, dt, data) of `rows` x `cols` numbers, row-major.
std::vector<double> matrixOf(const YAML::Node& root, const std::string& key, int rows, int cols, const std::string& path) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols) + " opencv-matrix (rows, cols, dt, data)";
  const YAML::Node n = root[key];
  if (!n) throw InputError(path, key, "a " + shape, "nothing");
  if (!n.IsMap()) throw InputError(yamlAt(path, n), key, "a " + shape);
  for (const char* k : {"rows", "cols", "data"})
    if (!n[k]) throw InputError(yamlAt(path, n), key + "." + k, "a value", "nothing");
  const double r = yamlNumber(n["rows"], path, key + ".rows"), c = yamlNumber(n["cols"], path, key + ".cols");
  const YAML::Node data = n["data"];
  if (r * c != rows * cols || !data.IsSequence() || data.size() != static_cast<size_t>(rows * cols))
    throw InputError(yamlAt(path, n), key, "a " + shape,
                     std::to_string(r) + " x " + std::to_string(c) + " with " +
                         (data.IsSequence() ? std::to_string(data.size()) + " numbers" : std::string("no list of data")));
  std::vector<double> out;
  for (size_t i = 0; i < data.size(); ++i) out.push_back(yamlNumber(data[i], path, key + ".data[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

OpenCvFisheyeCalibration readOpenCvFisheyeCalibration(const std::string& path) {
  // A calibration file is a few kilobytes (the rig files' bound).
  return parseOpenCvFisheyeCalibration(readRigFile(path), path);
}

// OpenCV writes YAML 1.0 with a `%YAML:1.0` directive and `!!opencv-matrix` tags; yaml-cpp reads
// the rest as it is (the directive line is dropped). The project's YAML reader, not OpenCV's
// FileStorage: on malformed files OpenCV's parser looped forever, allocated what `rows` asked for
// and threw exceptions of its own (the calibration fuzzer's findings); this one names the line.
OpenCvFisheyeCalibration parseOpenCvFisheyeCalibration(const std::string& text, const std::string& path) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(path, "", "an OpenCV FileStorage YAML file", "an empty file");
  std::string yaml = text;
  if (yaml.rfind("%YAML", 0) == 0) yaml.replace(0, yaml.find('\n') == std::string::npos ? yaml.size() : yaml.find('\n'), "");
  const YAML::Node root = loadYamlDocument(yaml, path);
  if (!root.IsMap()) throw InputError(path, "", "an OpenCV FileStorage YAML map of matrices");
  OpenCvFisheyeCalibration c;
  const std::vector<double> K = matrixOf(root, "camera_matrix", 3, 3, path);
  const std::vector<double> D = matrixOf(root, "dist_coeffs", 4, 1, path);
  const std::vector<double> res = matrixOf(root, "resolution", 2, 1, path);
  const std::vector<double> P = matrixOf(root, "project_matrix", 3, 3, path);
  const std::vector<double> scale = matrixOf(root, "scale_xy", 2, 1, path);
  const std::vector<double> shift = matrixOf(root, "shift_xy", 2, 1, path);
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) {
      c.K(r, q) = K[static_cast<size_t>(3 * r + q)];
      c.P(r, q) = P[static_cast<size_t>(3 * r + q)];
    }
  for (int i = 0; i < 4; ++i) c.D(i) = D[static_cast<size_t>(i)];
  if (!(c.K(0, 0) > 0 && c.K(1, 1) > 0) || c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
    throw InputError(path, "camera_matrix", "[fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  if (c.K(0, 1) != 0) throw InputError(path, "camera_matrix", "no skew (K[0][1] = 0)", std::to_string(c.K(0, 1)));
  const double w = res[0], h = res[1];
  if (w != std::floor(w) || h != std::floor(h) || w < 2 || h < 2 || w > kMaxImageSide || h > kMaxImageSide)
    throw InputError(path, "resolution", "[width, height], integers 2.." + std::to_string(kMaxImageSide));
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  const double sx = scale[0], sy = scale[1];
  if (!(sx > 0 && sy > 0)) throw InputError(path, "scale_xy", "positive scales");
  c.K_u = c.K;
  c.K_u(0, 0) *= sx;
  c.K_u(1, 1) *= sy;
  c.K_u(0, 2) += shift[0];
  c.K_u(1, 2) += shift[1];
  if (!(std::abs(c.P.determinant()) > 1e-15)) throw InputError(path, "project_matrix", "an invertible homography");
  return c;
}

GroundHomographyCalibration importOpenCvFisheyeSurround(const std::vector<std::pair<std::string, std::string>>& files,
                                                       const BirdsEyeLayout& layout, const std::string& layout_where,
                                                       const VehicleParams& vehicle, double fov_deg,
                                                       const std::string& name) {
  GroundHomographyCalibration calib;
  calib.name = name;
  calib.vehicle = vehicle;
  const Eigen::Matrix3d G = groundFromLayout(layout, vehicle);
  for (const auto& [camera, path] : files) {
    const BirdsEyeLayout::Camera* placed = layout.find(camera);
    if (!placed) throw InputError(layout_where, "cameras." + camera, "a placement for every imported camera", "none");
    const OpenCvFisheyeCalibration c = readOpenCvFisheyeCalibration(path);
    GroundHomographyCamera gc;
    gc.name = camera;
    gc.model = makeCameraModel("kannala_brandt", c.width, c.height, fov_deg,
                               {{"fx", c.K(0, 0)}, {"fy", c.K(1, 1)}, {"cx", c.K(0, 2)}, {"cy", c.K(1, 2)},
                                {"k1", c.D(0)}, {"k2", c.D(1)}, {"k3", c.D(2)}, {"k4", c.D(3)}},
                               path, "");
    gc.K_u = c.K_u;
    const Eigen::Matrix3d GL = G * layoutFromProjected(*placed);  // projected pixel -> ground
    gc.H_ground_from_undistorted = GL * c.P;
    if (std::abs(gc.H_ground_from_undistorted(2, 2)) > 1e-12) gc.H_ground_from_undistorted /= gc.H_ground_from_undistorted(2, 2);
    // The camera's band of the layout: its projected image's corners on the ground.
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{
             {-0.5, -0.5}, {placed->width_px - 0.5, -0.5}, {placed->width_px - 0.5, placed->height_px - 0.5},
             {-0.5, placed->height_px - 0.5}}) {
      const Eigen::Vector3d q = GL * Eigen::Vector3d(x, y, 1.0);
      gc.ground_region_B.push_back(q.head<2>() / q.z());
    }
    calib.cameras.push_back(gc);
  }
  return calib;
}

}  // namespace vilivo
