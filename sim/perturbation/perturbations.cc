#include "sim/perturbation/perturbations.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "vilivo/core/counter_rng.h"

namespace vilivo::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

// Sub-streams of RandomStream::kPerturbation, in the generator's camera field beside the camera.
enum SubStream : uint64_t { kDropout = 1, kExposure = 2, kCanJitter = 3 };
uint64_t subKey(SubStream s, size_t camera) { return (static_cast<uint64_t>(s) << 8) | (camera & 0xFF); }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const char* cameraFaultName(CameraFault f) {
  switch (f) {
    case CameraFault::kNone: return "none";
    case CameraFault::kMissing: return "missing";
    case CameraFault::kFrozen: return "frozen";
    case CameraFault::kBlack: return "black";
  }
  return "?";
}

Eigen::Isometry3d CameraMountError::T_Ccal_C(const Eigen::Isometry3d& T_B_C, double t) const {
  const Eigen::Vector3d r = (rotation_deg + drift_deg_per_min * (t / 60.0)) * kDeg;
  const Eigen::Matrix3d R_err = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  Eigen::Isometry3d T_B_Ctrue = Eigen::Isometry3d::Identity();
  T_B_Ctrue.linear() = R_err * T_B_C.linear();
  T_B_Ctrue.translation() = T_B_C.translation() + translation_m;
  return T_B_C.inverse() * T_B_Ctrue;
}

bool CameraDropouts::fails(const std::string& camera) const {
  return cameras.empty() || std::find(cameras.begin(), cameras.end(), camera) != cameras.end();
}

bool Perturbations::anyCamera() const {
  return !camera_mount.empty() || dropouts.active() || exposure_steps.active() || sun_glare.active();
}

void Perturbations::addSunGlare(const RigCamera& camera, const Eigen::Isometry3d& T_W_C, const Eigen::Vector3d& sun_W,
                                cv::Mat* bgr) const {
  if (!sun_glare.active() || bgr->empty()) return;
  const Eigen::Vector3d sun_C = (T_W_C.linear().transpose() * sun_W).normalized();
  // The glare reaches a few radii; a sun further than that outside the field of view adds nothing.
  const double r = sun_glare.radius_deg * kDeg;
  if (std::acos(std::clamp(sun_C.z(), -1.0, 1.0)) > camera.model->maxTheta() + 6.0 * r) return;
  static const std::array<float, 256> to_linear = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double v = i / 255.0;
      t[i] = static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  const auto to_srgb = [](double l) {
    l = std::clamp(l, 0.0, 1.0);
    const double v = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
    return static_cast<uint8_t>(std::lround(255.0 * v));
  };
  for (int y = 0; y < bgr->rows; ++y) {
    uint8_t* row = bgr->ptr<uint8_t>(y);
    for (int x = 0; x < bgr->cols; ++x) {
      Eigen::Vector3d ray;
      if (!camera.model->unproject(Eigen::Vector2d(x, y), &ray)) continue;
      const double a = std::acos(std::clamp(ray.normalized().dot(sun_C), -1.0, 1.0)) / r;
      const double g = sun_glare.strength / (1.0 + a * a);
      for (int c = 0; c < 3; ++c) row[3 * x + c] = to_srgb(to_linear[row[3 * x + c]] + g);
    }
  }
}

bool Perturbations::any() const {
  return anyCamera() || can.active() || !wheel_slip.empty();
}

std::string Perturbations::summary() const {
  std::string s;
  for (const CameraMountError& m : camera_mount)
    s += "camera_mount " + m.camera + ": roll/pitch/yaw " + fmt(m.rotation_deg.x()) + "/" + fmt(m.rotation_deg.y()) +
         "/" + fmt(m.rotation_deg.z()) + " deg, offset " + fmt(m.translation_m.x()) + " " + fmt(m.translation_m.y()) +
         " " + fmt(m.translation_m.z()) + " m, drift " + fmt(m.drift_deg_per_min.x()) + "/" +
         fmt(m.drift_deg_per_min.y()) + "/" + fmt(m.drift_deg_per_min.z()) + " deg/min\n";
  if (dropouts.active()) {
    std::string kinds, cams;
    for (CameraFault k : dropouts.kinds) kinds += (kinds.empty() ? "" : ", ") + std::string(cameraFaultName(k));
    for (const std::string& c : dropouts.cameras) cams += (cams.empty() ? "" : ", ") + c;
    s += "dropouts: " + fmt(100.0 * dropouts.rate) + " % of frames in bursts of " + std::to_string(dropouts.burst_frames) +
         ", " + kinds + ", cameras " + (cams.empty() ? "all" : cams) + "\n";
  }
  if (exposure_steps.active())
    s += "exposure_steps: every " + fmt(exposure_steps.period_s) + " s, up to " + fmt(exposure_steps.stops) + " stops\n";
  if (sun_glare.active())
    s += "sun_glare: " + fmt(sun_glare.strength) + " of full scale at the sun, radius " + fmt(sun_glare.radius_deg) + " deg\n";
  if (can.active())
    s += "can: stamps " + fmt(1000.0 * can.time_offset_s) + " ms late, jitter " + fmt(1000.0 * can.jitter_s) + " ms\n";
  for (const WheelSlip& w : wheel_slip)
    s += "wheel_slip: " + fmt(100.0 * w.slip) + " % from " + fmt(w.from_s) + " to " + fmt(w.to_s) + " s\n";
  if (!s.empty()) s += "seed: " + std::to_string(seed) + "\n";
  return s;
}

nlohmann::json Perturbations::toJson() const {
  if (!any()) return nullptr;
  nlohmann::json j;
  j["seed"] = seed;
  if (!camera_mount.empty()) {
    nlohmann::json m = nlohmann::json::object();
    for (const CameraMountError& e : camera_mount)
      m[e.camera] = {{"roll_deg", e.rotation_deg.x()},          {"pitch_deg", e.rotation_deg.y()},
                     {"yaw_deg", e.rotation_deg.z()},           {"x", e.translation_m.x()},
                     {"y", e.translation_m.y()},                {"z", e.translation_m.z()},
                     {"drift_roll_deg_min", e.drift_deg_per_min.x()}, {"drift_pitch_deg_min", e.drift_deg_per_min.y()},
                     {"drift_yaw_deg_min", e.drift_deg_per_min.z()}};
    j["camera_mount"] = m;
  }
  if (dropouts.active()) {
    std::vector<std::string> kinds;
    for (CameraFault k : dropouts.kinds) kinds.push_back(cameraFaultName(k));
    j["dropouts"] = {{"rate", dropouts.rate}, {"burst_frames", dropouts.burst_frames}, {"kinds", kinds},
                     {"cameras", dropouts.cameras}};
  }
  if (exposure_steps.active())
    j["exposure_steps"] = {{"period_s", exposure_steps.period_s}, {"stops", exposure_steps.stops}};
  if (sun_glare.active()) j["sun_glare"] = {{"strength", sun_glare.strength}, {"radius_deg", sun_glare.radius_deg}};
  if (can.active())
    j["can"] = {{"time_offset_s", can.time_offset_s}, {"jitter_s", can.jitter_s}};
  if (!wheel_slip.empty()) {
    nlohmann::json w = nlohmann::json::array();
    for (const WheelSlip& s : wheel_slip) w.push_back({{"from_s", s.from_s}, {"to_s", s.to_s}, {"slip", s.slip}});
    j["wheel_slip"] = w;
  }
  return j;
}

std::vector<CameraConditions> Perturbations::cameraConditions(const Rig& rig, double t) const {
  const bool steps = exposure_steps.active();
  if (camera_mount.empty() && !steps) return {};
  std::vector<CameraConditions> out(rig.cameras.size());
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    for (const CameraMountError& m : camera_mount)
      if (m.camera == rig.cameras[c].name) out[c].T_Ccal_C = m.T_Ccal_C(rig.cameras[c].T_B_C, t);
    if (steps) {
      // Each camera steps at its own phase; step j's gain is its own draw.
      const double phase = CounterRng(seed, RandomStream::kPerturbation, 0, subKey(kExposure, c)).uniform();
      const double j = std::floor(t / exposure_steps.period_s + phase);
      const double u = CounterRng(seed, RandomStream::kPerturbation, static_cast<uint64_t>(j) + 1, subKey(kExposure, c))
                           .uniform();
      out[c].exposure_gain = static_cast<float>(std::exp2(exposure_steps.stops * (2.0 * u - 1.0)));
    }
  }
  return out;
}

bool Perturbations::burstFaulty(uint64_t burst, size_t camera, CameraFault* kind) const {
  CounterRng rng(seed, RandomStream::kPerturbation, burst, subKey(kDropout, camera));
  if (!(rng.uniform() < dropouts.rate)) return false;
  if (kind) {
    const size_t k = std::min(dropouts.kinds.size() - 1, static_cast<size_t>(rng.uniform() * dropouts.kinds.size()));
    *kind = dropouts.kinds[k];
  }
  return true;
}

CameraFault Perturbations::cameraFault(size_t frame, size_t camera, const std::string& name) const {
  if (!dropouts.active() || !dropouts.fails(name)) return CameraFault::kNone;
  CameraFault f = CameraFault::kNone;
  if (!burstFaulty(frame / static_cast<size_t>(dropouts.burst_frames), camera, &f)) return CameraFault::kNone;
  if (f == CameraFault::kFrozen && frozenSource(frame, camera, name) == frame) return CameraFault::kBlack;
  return f;
}

size_t Perturbations::frozenSource(size_t frame, size_t camera, const std::string& name) const {
  const size_t burst = static_cast<size_t>(dropouts.burst_frames);
  const bool fails = dropouts.fails(name);
  // Back burst by burst to one without a fault; its last frame is the last good image. A bounded
  // search: at rates near 1 a camera may have no good image for long, and then it shows black.
  for (size_t b = frame / burst, tries = 0; b > 0 && tries < 1000; --b, ++tries)
    if (!fails || !burstFaulty(b - 1, camera)) return b * burst - 1;
  return frame;
}

double Perturbations::wheelSpeedFactor(double t) const {
  double f = 1.0;
  for (const WheelSlip& w : wheel_slip)
    if (t >= w.from_s && t <= w.to_s) f *= 1.0 + w.slip;
  return f;
}

double Perturbations::canStamp(double t, uint64_t index) const {
  double stamp = t + can.time_offset_s;
  if (can.jitter_s > 0.0) {
    CounterRng rng(seed, RandomStream::kPerturbation, index, subKey(kCanJitter, 0));
    stamp += can.jitter_s * std::clamp(rng.normal(), -3.0, 3.0);
  }
  return stamp;
}

}  // namespace vilivo::sim
