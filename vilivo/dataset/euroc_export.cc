#include "vilivo/dataset/euroc_export.h"

#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/rig_import.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/png_encoder.h"

namespace vilivo {

namespace fs = std::filesystem;

KannalaBrandtFit fitKannalaBrandt(const RadialPoly& lens) {
  const double tmax = lens.maxTheta();
  const int n = 400;
  Eigen::MatrixXd A(n, 5);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double t = tmax * (i + 0.5) / n;
    double p = t;
    for (int k = 0; k < 5; ++k) {
      A(i, k) = p;
      p *= t * t;
    }
    b(i) = lens.g(t);
  }
  const Eigen::VectorXd a = A.colPivHouseholderQr().solve(b);
  KannalaBrandt::Intrinsics k{};
  k.fx = a(0);
  k.fy = a(0) * lens.intrinsics().aspect_ratio;
  k.cx = lens.cx();
  k.cy = lens.cy();
  k.k1 = a(1) / a(0);
  k.k2 = a(2) / a(0);
  k.k3 = a(3) / a(0);
  k.k4 = a(4) / a(0);
  KannalaBrandtFit fit;
  fit.model = std::make_unique<KannalaBrandt>(lens.width(), lens.height(), lens.fovDeg(), k);
  double sum = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = tmax * i / 1000.0;
    const double e = std::abs(k.fx * fit.model->g(t) - lens.g(t));
    sum += e * e;
    fit.max_px = std::max(fit.max_px, e);
  }
  fit.rms_px = std::sqrt(sum / 1001.0);
  return fit;
}

namespace {

std::string ns(double t, long long epoch_ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld", epoch_ns + static_cast<long long>(std::llround(t * 1e9)));
  return buf;
}

// A trajectory with the epoch added (seconds; TUM files keep 9 decimals).
Trajectory shifted(const Trajectory& t, long long epoch_ns) {
  Trajectory out = t;
  const double epoch_s = static_cast<double>(epoch_ns) * 1e-9;
  for (auto& p : out) p.timestamp += epoch_s;
  return out;
}

}  // namespace

EurocExportReport exportEuroc(const DatasetReader& dataset, const std::string& camera, const std::string& out_dir,
                              const EurocExportOptions& options) {
  const long long epoch = options.epoch_ns;
  const RigCamera* cam = dataset.rig().find(camera);
  if (!cam) {
    std::string names;
    for (const auto& c : dataset.rig().cameras) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError(dataset.dir(), "--camera", "a camera of the rig (" + names + ")", "'" + camera + "'");
  }
  EurocExportReport report;
  RigCamera exported = *cam;
  if (const auto* rp = dynamic_cast<const RadialPoly*>(cam->model.get())) {
    KannalaBrandtFit fit = fitKannalaBrandt(*rp);
    report.fitted = true;
    report.fit_rms_px = fit.rms_px;
    report.fit_max_px = fit.max_px;
    exported.model = std::move(fit.model);
  }
  report.camera_model = exported.model->modelName();
  Rig one;
  one.name = dataset.rig().name + "-" + camera;
  one.vehicle = dataset.rig().vehicle;
  one.cameras = {exported};
  const fs::path root = fs::path(out_dir);
  const fs::path cam0 = root / "mav0" / "cam0";
  fs::create_directories(cam0 / "data");

  std::string csv = "#timestamp [ns],filename\n";
  for (size_t f = 0; f < dataset.frameCount(); ++f) {
    const std::string name = ns(dataset.timestamp(f), epoch) + ".png";
    const std::string dst = (cam0 / "data" / name).string();
    if (fs::path(dataset.rgbPath(camera, f)).extension() == ".png") {
      writeFileAtomic(dst, dataset.rgbBytes(camera, f));
    } else {
      const std::vector<uint8_t> buf = encodePng(dataset.rgb(camera, f));
      writeFileAtomic(dst, std::string(buf.begin(), buf.end()));
    }
    csv += ns(dataset.timestamp(f), epoch) + "," + name + "\n";
  }
  writeFileAtomic((cam0 / "data.csv").string(), csv);
  report.frames = dataset.frameCount();

  // sensor.yaml in EuRoC's format (T_BS: the camera in the body frame B).
  const CameraParams p = exported.model->params();
  std::map<std::string, double> k(p.begin(), p.end());
  const Eigen::Matrix4d T = exported.T_B_C.matrix();
  std::string y = "# General sensor definitions.\nsensor_type: camera\ncomment: vilivo camera " + camera;
  y += report.fitted ? " (WoodScape radial_poly lens exported as a fitted Kannala-Brandt model)\n" : "\n";
  y += "\n# Sensor extrinsics wrt. the body-frame (the vehicle base B).\nT_BS:\n  cols: 4\n  rows: 4\n  data: [";
  char buf[256];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%.12g%s", T(r, c), r == 3 && c == 3 ? "" : ", ");
      y += buf;
    }
  y += "]\n\n# Camera specific definitions.\n";
  const double rate = dataset.frameCount() > 1
                          ? (dataset.frameCount() - 1) / (dataset.timestamp(dataset.frameCount() - 1) - dataset.timestamp(0))
                          : 0.0;
  std::snprintf(buf, sizeof buf, "rate_hz: %.6g\n", rate);
  y += buf;
  y += "resolution: [" + std::to_string(exported.model->width()) + ", " + std::to_string(exported.model->height()) + "]\n";
  const std::string m = exported.model->modelName();
  if (m == "double_sphere") {
    std::snprintf(buf, sizeof buf, "camera_model: ds\nintrinsics: [%.12g, %.12g, ", k["xi"], k["alpha"]);
    y += buf;
    std::snprintf(buf, sizeof buf, "%.12g, %.12g, %.12g, %.12g]\n", k["fx"], k["fy"], k["cx"], k["cy"]);
    y += buf;
    y += "distortion_model: none\ndistortion_coefficients: []\n";
  } else {
    std::snprintf(buf, sizeof buf, "camera_model: pinhole\nintrinsics: [%.12g, %.12g, ", k["fx"], k["fy"]);
    y += buf;
    std::snprintf(buf, sizeof buf, "%.12g, %.12g]\n", k["cx"], k["cy"]);
    y += buf;
    if (m == "kannala_brandt") {
      y += "distortion_model: equidistant\ndistortion_coefficients: [";
      std::snprintf(buf, sizeof buf, "%.12g, %.12g, %.12g, %.12g]\n", k["k1"], k["k2"], k["k3"], k["k4"]);
      y += buf;
    } else {
      y += "distortion_model: radial-tangential\ndistortion_coefficients: [0, 0, 0, 0]\n";
    }
  }
  writeFileAtomic((cam0 / "sensor.yaml").string(), y);
  writeFileAtomic((root / "camchain.yaml").string(), formatKalibrCamchain(one, Eigen::Isometry3d::Identity()));

  const Trajectory& gt = dataset.groundTruth();
  if (!gt.empty()) {
    std::string g =
        "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
        "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
        "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
    for (size_t i = 0; i < gt.size(); ++i) {
      const size_t i0 = i == 0 ? 0 : i - 1, i1 = i + 1 < gt.size() ? i + 1 : i;
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      if (i1 > i0)
        v = (gt[i1].T_W_B.translation() - gt[i0].T_W_B.translation()) / (gt[i1].timestamp - gt[i0].timestamp);
      const Eigen::Vector3d t = gt[i].T_W_B.translation();
      const Eigen::Quaterniond q(gt[i].T_W_B.linear());
      char line[512];
      std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,0,0,0,0,0,0\n",
                    ns(gt[i].timestamp, epoch).c_str(), t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z());
      g += line;
    }
    writeFileAtomic((root / "mav0" / "state_groundtruth_estimate0" / "data.csv").string(), g);
    writeTum((root / "groundtruth.tum").string(), shifted(gt, epoch));
    Trajectory camera_gt = shifted(gt, epoch);
    for (auto& p : camera_gt) p.T_W_B = p.T_W_B * exported.T_B_C;  // T_W_C, in the same field
    writeTum((root / "groundtruth_camera.tum").string(), camera_gt);
  }
  // The times mono_euroc reads, ORB-SLAM3's settings, and the image circle a KB8 model can use.
  std::string stamps;
  for (size_t f = 0; f < dataset.frameCount(); ++f) stamps += ns(dataset.timestamp(f), epoch) + "\n";
  writeFileAtomic((root / "timestamps.txt").string(), stamps);
  const double fx = k["fx"], fy = k["fy"], cx = k["cx"], cy = k["cy"];
  double g90 = 0.0;
  if (m == "kannala_brandt") {
    const auto& kb = static_cast<const KannalaBrandt&>(*exported.model);
    g90 = kb.g(0.5 * M_PI);
  } else if (m == "pinhole") {
    g90 = 1e9;  // a pinhole sees less than 90 deg: its whole image
  }
  if (g90 > 0.0) {
    report.kb8_radius_px = m == "kannala_brandt" ? fx * g90 : 0.0;
    cv::Mat mask(exported.model->height(), exported.model->width(), CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u) {
        const double du = (u - cx) / (fx * g90), dv = (v - cy) / (fy * g90);
        if (du * du + dv * dv <= 1.0) mask.at<uint8_t>(v, u) = 255;
      }
    const std::vector<uint8_t> png = encodePng(mask);
    writeFileAtomic((root / "mask.png").string(), std::string(png.begin(), png.end()));
    std::string o = "%YAML:1.0\n# ORB-SLAM3 settings for camera " + camera + " of " + dataset.dir() +
                    " (vilivo export euroc). Run: mono_euroc ORBvoc.txt orbslam3.yaml " + root.string() +
                    " timestamps.txt\nFile.version: \"1.0\"\n";
    char b2[2048];
    if (m == "kannala_brandt") {
      std::snprintf(b2, sizeof b2,
                    "Camera.type: \"KannalaBrandt8\"\nCamera1.fx: %.9f\nCamera1.fy: %.9f\nCamera1.cx: %.9f\nCamera1.cy: %.9f\n"
                    "Camera1.k1: %.12g\nCamera1.k2: %.12g\nCamera1.k3: %.12g\nCamera1.k4: %.12g\n",
                    fx, fy, cx, cy, k["k1"], k["k2"], k["k3"], k["k4"]);
    } else {
      std::snprintf(b2, sizeof b2,
                    "Camera.type: \"PinHole\"\nCamera1.fx: %.9f\nCamera1.fy: %.9f\nCamera1.cx: %.9f\nCamera1.cy: %.9f\n"
                    "Camera1.k1: 0.0\nCamera1.k2: 0.0\nCamera1.p1: 0.0\nCamera1.p2: 0.0\n",
                    fx, fy, cx, cy);
    }
    o += b2;
    std::snprintf(b2, sizeof b2,
                  "Camera.width: %d\nCamera.height: %d\nCamera.fps: %.6g\n# The images are read as OpenCV's BGR.\n"
                  "Camera.RGB: 0\n# KB8 clamps theta at 90 deg: the usable circle has a radius of %.1f px (mask.png).\n"
                  "ORBextractor.nFeatures: 1500\nORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n"
                  "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n"
                  "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\nViewer.GraphLineWidth: 0.9\n"
                  "Viewer.PointSize: 2.0\nViewer.CameraSize: 0.08\nViewer.CameraLineWidth: 3.0\n"
                  "Viewer.ViewpointX: 0.0\nViewer.ViewpointY: -0.7\nViewer.ViewpointZ: -1.8\nViewer.ViewpointF: 500.0\n",
                  exported.model->width(), exported.model->height(), rate, report.kb8_radius_px);
    o += b2;
    writeFileAtomic((root / "orbslam3.yaml").string(), o);
    report.orbslam3_settings = true;
  }
  if (!dataset.odometry().empty())
    writeFileAtomic((root / "mav0" / "odometry0" / "data.csv").string(), formatOdometryCsv(dataset.odometry()));
  return report;
}

}  // namespace vilivo
