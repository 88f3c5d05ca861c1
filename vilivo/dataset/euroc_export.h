// Exports one camera of a dataset in the EuRoC MAV layout, so that other estimators (ORB-SLAM3
// with its Kannala-Brandt fisheye model, Basalt, OpenVINS) run on the very same images:
//
//   DIR/mav0/cam0/data/<timestamp_ns>.png, DIR/mav0/cam0/data.csv, DIR/mav0/cam0/sensor.yaml
//   DIR/mav0/state_groundtruth_estimate0/data.csv   (T_W_B as p_RS_R, q_RS; velocity; zero biases)
//   DIR/mav0/odometry0/data.csv                     (the CAN messages, as in the dataset)
//   DIR/camchain.yaml                               (Kalibr, the IMU frame taken as B)
//   DIR/groundtruth.tum                             (T_W_B, the vehicle: what vilivo estimates)
//   DIR/groundtruth_camera.tum                      (T_W_C of the exported camera: what a camera-only
//                                                    estimator outputs; or `vilivo eval --est-frame camera`)
//   DIR/orbslam3.yaml                               (ORB-SLAM3's settings: KannalaBrandt8 Camera1.*)
//   DIR/timestamps.txt                              (one image time in ns a line, as mono_euroc reads)
//   DIR/mask.png                                    (the image circle a KB8 model can use, theta <= 90 deg)
//
// Times are the dataset's plus an epoch offset (EurocExportOptions, default 1.6e9 s), so that tools
// which take 0 as "unset" are safe; the TUM files carry the same times in seconds.
//
// Kalibr and EuRoC have no model for WoodScape's radial_poly lens: such a camera is exported as
// the Kannala-Brandt (pinhole-equi) model fitted to it by least squares over its field of view;
// the fit's error is reported.
#pragma once

#include <memory>
#include <string>

#include "vilivo/core/kannala_brandt.h"
#include "vilivo/core/radial_poly.h"
#include "vilivo/dataset/dataset_reader.h"

namespace vilivo {

struct KannalaBrandtFit {
  std::unique_ptr<KannalaBrandt> model;
  double rms_px = 0.0;  // image-radius error over theta in [0, fov/2], pixels
  double max_px = 0.0;
};

// theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8) fitted to rho(theta) / fx, fy = fx * aspect.
KannalaBrandtFit fitKannalaBrandt(const RadialPoly& lens);

struct EurocExportOptions {
  long long epoch_ns = 1600000000LL * 1000000000LL;  // added to every time (2020-09-13)
};

struct EurocExportReport {
  size_t frames = 0;
  std::string camera_model;  // what the camera was exported as
  double fit_rms_px = 0.0, fit_max_px = 0.0;  // for a fitted radial_poly lens
  bool fitted = false;
  double kb8_radius_px = 0.0;  // the image radius (along x) at theta = 90 deg: mask.png's circle
  bool orbslam3_settings = false;  // orbslam3.yaml written (a Kannala-Brandt or pinhole camera)
};

EurocExportReport exportEuroc(const DatasetReader& dataset, const std::string& camera, const std::string& out_dir,
                              const EurocExportOptions& options = {});

}  // namespace vilivo
