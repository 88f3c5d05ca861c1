// What goes wrong with a real car's sensors, as controlled and repeatable axes (a scenario's
// `perturbations` block, docs/scenario-format.md#perturbations): each perturbation has a
// magnitude and draws from its own seeded stream, and is applied where it happens on a car:
//
//  - camera_mount: a camera knocked off its mount, a fixed rotation and offset, or a slow drift.
//    The renderer sees the moved camera; the dataset's calibration (and so the odometry) keeps
//    the rig's.
//  - dropouts: a camera's frame missing (no file), frozen (the last good image repeated) or black,
//    at a rate, in bursts.
//  - exposure_steps: each camera's auto-exposure jumps to a new gain at intervals.
//  - sun_glare: the veiling glare of a lens looking near the sun.
//  - can: the CAN messages stamped late or early (a clock offset) and with jitter.
//  - wheel_slip: the wheels read fast on stretches of the drive (spinning on a wet ramp).
//
// Everything is a pure function of the block, its seed and (frame, camera) or the time, so that a
// render split in parts, resumed or run on any thread count gives the same bytes.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/render/frame_renderer.h"
#include "vilivo/core/can_sample.h"
#include "vilivo/core/rig.h"

namespace vilivo::sim {

struct CameraMountError {
  std::string camera;  // a rig camera's name
  // roll, pitch, yaw about the vehicle's x (forward), y (left), z (up) axes through the camera
  // centre, applied in that order (R = Rz(yaw) Ry(pitch) Rx(roll)), in degrees.
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();       // in the vehicle frame B
  Eigen::Vector3d drift_deg_per_min = Eigen::Vector3d::Zero();  // added to rotation_deg per minute

  // The true camera in the calibrated one at time t: T_B_C(true) = T_B_C * T_Ccal_C.
  Eigen::Isometry3d T_Ccal_C(const Eigen::Isometry3d& T_B_C, double t) const;
};

enum class CameraFault : uint8_t { kNone = 0, kMissing, kFrozen, kBlack };
const char* cameraFaultName(CameraFault f);

struct CameraDropouts {
  double rate = 0.0;      // expected share of a camera's frames that are faulty, [0, 1]
  int burst_frames = 1;   // a fault lasts this many frames (frames are grouped in bursts)
  std::vector<CameraFault> kinds = {CameraFault::kMissing, CameraFault::kFrozen, CameraFault::kBlack};  // equally likely
  std::vector<std::string> cameras;  // the cameras that fail; empty: every camera

  bool active() const { return rate > 0.0 && !kinds.empty(); }
  bool fails(const std::string& camera) const;  // the camera is one that fails
};

struct ExposureSteps {
  double period_s = 0.0;  // a new gain every period (each camera at its own phase); 0: off
  double stops = 0.0;     // gain = 2^u, u uniform in [-stops, stops]

  bool active() const { return period_s > 0.0 && stops > 0.0; }
};

struct SunGlare {
  double strength = 0.0;    // veiling glare at the sun's image, in full-scale linear signal; 0: off
  double radius_deg = 8.0;  // it falls off as 1 / (1 + (angle / radius)^2) from the sun's direction

  bool active() const { return strength > 0.0; }
};

struct CanTiming {
  double time_offset_s = 0.0;  // every message stamped this late (negative: early)
  double jitter_s = 0.0;       // plus N(0, jitter) per message, clipped at 3 sigma

  bool active() const { return time_offset_s != 0.0 || jitter_s > 0.0; }
};

struct WheelSlip {
  double from_s = 0.0, to_s = 0.0;  // the stretch, in seconds of the drive
  double slip = 0.0;                // the wheel speeds read (1 + slip) times the true speed
};

struct Perturbations {
  uint64_t seed = 0;      // the scenario's seed unless the block gives its own
  bool own_seed = false;  // the block gives its own (a --seed for the scenario leaves it)
  std::vector<CameraMountError> camera_mount;
  CameraDropouts dropouts;
  ExposureSteps exposure_steps;
  SunGlare sun_glare;
  CanTiming can;
  std::vector<WheelSlip> wheel_slip;

  bool any() const;
  bool anyCamera() const;  // mount errors, dropouts, exposure steps or glare
  // One line each, for `vilivo scenario show` ("" when there are none).
  std::string summary() const;
  // The block as JSON for the dataset's manifest (null when there are none).
  nlohmann::json toJson() const;

  // What each rig camera sees differently in the frame at time t (empty when nothing does).
  std::vector<CameraConditions> cameraConditions(const Rig& rig, double t) const;
  // The fault of a camera's image in a frame. A frozen image repeats the camera's last good image
  // before the burst (frozenSource); where there is none (the first bursts) the fault is black.
  CameraFault cameraFault(size_t frame, size_t camera, const std::string& name) const;
  // The frame whose image a frozen fault at `frame` repeats: the last frame before its burst
  // without a fault.
  size_t frozenSource(size_t frame, size_t camera, const std::string& name) const;
  // Sun glare on one camera's 8-bit BGR image (after the sensor, as a lens's veiling glare lies
  // over what the sensor records): each pixel's linear signal gains strength / (1 + (a / r)^2),
  // a the angle between its ray and the sun's direction; nothing when the sun is not in view.
  // T_W_C: the camera as it was when the image was taken (its true mount).
  void addSunGlare(const RigCamera& camera, const Eigen::Isometry3d& T_W_C, const Eigen::Vector3d& sun_W,
                   cv::Mat* bgr) const;
  // The wheel-speed factor at time t (1 + slip on a stretch, 1 elsewhere).
  double wheelSpeedFactor(double t) const;
  // The stamp of the CAN message `index` taken at time t.
  double canStamp(double t, uint64_t index) const;

 private:
  // Whether burst `burst` of a camera is faulty, and the kind drawn for it.
  bool burstFaulty(uint64_t burst, size_t camera, CameraFault* kind = nullptr) const;
};

}  // namespace vilivo::sim
