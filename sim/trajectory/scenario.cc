#include "sim/trajectory/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <set>

#include "sim/scene/actor_models.h"
#include "sim/scene/semantic_class.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/path_policy.h"
#include "vilivo/core/yaml_document.h"

namespace vilivo::sim {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Strict YAML access with errors naming file:line and the field's path.
class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.line >= 0 ? file_ + ":" + std::to_string(m.line + 1) : file_;
  }
  void map(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) throw InputError(at(n), field, "a map");
  }
  void keys(const YAML::Node& n, const std::set<std::string>& allowed, const std::string& field) const {
    map(n, field);
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw InputError(at(kv.first), field.empty() ? "(key)" : field, "keys that are names", "a list or map as a key");
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw InputError(at(kv.first), field.empty() ? key : field + "." + key,
                         "one of the keys " + list, "unknown key '" + key + "'");
      }
    }
  }
  YAML::Node required(const YAML::Node& n, const std::string& key, const std::string& field) const {
    const YAML::Node v = n[key];
    if (!v) throw InputError(at(n), join(field, key), "a value", "nothing (missing)");
    return v;
  }
  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) throw InputError(at(n), field, "a number", "a list or map");
    const std::string s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end == s.c_str() || *end != '\0') throw InputError(at(n), field, "a number", "'" + s + "'");
    if (!std::isfinite(v)) throw InputError(at(n), field, "a finite number", s);
    return v;
  }
  double numberOr(const YAML::Node& m, const std::string& key, const std::string& field, double dflt) const {
    const YAML::Node n = m[key];
    return n ? number(n, join(field, key)) : dflt;
  }
  double nonNegative(const YAML::Node& m, const std::string& key, const std::string& field, double dflt) const {
    const double v = numberOr(m, key, field, dflt);
    if (v < 0.0) throw InputError(at(m[key]), join(field, key), "a number >= 0", fmt(v));
    return v;
  }
  double positive(const YAML::Node& m, const std::string& key, const std::string& field, double dflt) const {
    const double v = numberOr(m, key, field, dflt);
    if (!(v > 0.0)) throw InputError(at(m[key] ? m[key] : m), join(field, key), "a positive number", fmt(v));
    return v;
  }
  bool boolean(const YAML::Node& m, const std::string& key, const std::string& field, bool dflt) const {
    const YAML::Node n = m[key];
    if (!n) return dflt;
    if (n.IsScalar()) {
      const std::string s = n.Scalar();
      if (s == "true") return true;
      if (s == "false") return false;
    }
    throw InputError(at(n), join(field, key), "true or false", n.IsScalar() ? "'" + n.Scalar() + "'" : "a list or map");
  }
  std::string string(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) throw InputError(at(n), field, "a string", "a list or map");
    return n.Scalar();
  }
  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

struct Context {
  const Parser& p;
  const VehicleParams& vehicle;
};

double minRadius(const VehicleParams& v) { return v.wheelbase / std::tan(v.maxSteeringAngle()); }

// A manoeuvre's length within kMaxManoeuvreLength (it sizes the speed profile's grid).
void requireManoeuvreLength(const Parser& p, const YAML::Node& at, const std::string& field, double length) {
  if (length > kMaxManoeuvreLength)
    throw InputError(p.at(at), field, "a manoeuvre of at most " + fmt(kMaxManoeuvreLength) + " m", fmt(length) + " m");
}

// A drive manoeuvre: straight (length) or arc (radius or steering_deg; length or angle_deg).
Manoeuvre parseDrive(const Context& c, const YAML::Node& body, bool arc, int direction,
                     const std::string& field) {
  const Parser& p = c.p;
  Manoeuvre m;
  m.kind = Manoeuvre::Kind::kDrive;
  m.direction = direction;
  m.where = p.at(body);
  m.field = field;
  if (body.IsScalar() && !arc) {
    m.length = p.number(body, field + ".length");
    if (!(m.length > 0.0)) throw InputError(p.at(body), field + ".length", "a positive length", fmt(m.length));
    requireManoeuvreLength(p, body, field + ".length", m.length);
    return m;
  }
  p.keys(body, {"length", "radius", "steering_deg", "angle_deg", "max_speed"}, field);
  m.max_speed = p.nonNegative(body, "max_speed", field, 0.0);
  const bool has_r = static_cast<bool>(body["radius"]), has_s = static_cast<bool>(body["steering_deg"]);
  if (has_r && has_s)
    throw InputError(p.at(body), field, "either radius or steering_deg", "both");
  if (!arc && !has_r && !has_s) {
    if (body["angle_deg"]) throw InputError(p.at(body["angle_deg"]), field + ".angle_deg", "no angle for a straight manoeuvre (give radius or steering_deg)");
  } else if (!has_r && !has_s) {
    throw InputError(p.at(body), field, "radius or steering_deg for an arc", "neither");
  }
  double kappa = 0.0;
  if (has_r) {
    const double r = p.number(body["radius"], field + ".radius");
    if (std::abs(r) < minRadius(c.vehicle) - 1e-9)
      throw InputError(p.at(body["radius"]), field + ".radius",
                       "a radius of at least " + fmt(minRadius(c.vehicle)) +
                           " m (the vehicle's steering limit of " + fmt(c.vehicle.max_steering_angle_deg) + " deg)",
                       fmt(r));
    kappa = 1.0 / r;
    m.steering = std::atan(c.vehicle.wheelbase * kappa);
  } else if (has_s) {
    const double s = p.number(body["steering_deg"], field + ".steering_deg");
    if (std::abs(s) > c.vehicle.max_steering_angle_deg + 1e-9)
      throw InputError(p.at(body["steering_deg"]), field + ".steering_deg",
                       "a steering angle within the vehicle's limit of +-" + fmt(c.vehicle.max_steering_angle_deg) + " deg",
                       fmt(s));
    m.steering = s * kDeg;
    kappa = std::tan(m.steering) / c.vehicle.wheelbase;
  }
  const bool has_len = static_cast<bool>(body["length"]), has_ang = static_cast<bool>(body["angle_deg"]);
  if (has_len == has_ang)
    throw InputError(p.at(body), field, "exactly one of length and angle_deg", has_len ? "both" : "neither");
  if (has_len) {
    m.length = p.number(body["length"], field + ".length");
    if (!(m.length > 0.0)) throw InputError(p.at(body["length"]), field + ".length", "a positive length", fmt(m.length));
  } else {
    const double a = p.number(body["angle_deg"], field + ".angle_deg");
    if (!(a > 0.0)) throw InputError(p.at(body["angle_deg"]), field + ".angle_deg", "a positive angle (the sign of radius or steering_deg gives the side)", fmt(a));
    if (std::abs(kappa) < 1e-12) throw InputError(p.at(body["angle_deg"]), field + ".angle_deg", "a curved arc for an angle");
    m.length = a * kDeg / std::abs(kappa);
  }
  requireManoeuvreLength(p, body, field + (has_len ? ".length" : ".angle_deg"), m.length);
  return m;
}

std::vector<Manoeuvre> parsePath(const Context& c, const YAML::Node& n, const std::string& prefix = "path") {
  const Parser& p = c.p;
  if (!n.IsSequence() || n.size() == 0) throw InputError(p.at(n), prefix, "a non-empty list of manoeuvres");
  std::vector<Manoeuvre> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string field = prefix + "[" + std::to_string(i) + "]";
    const YAML::Node item = n[i];
    if (!item.IsMap() || item.size() != 1)
      throw InputError(p.at(item), field, "a map with one key: straight, arc, reverse or stop");
    if (!item.begin()->first.IsScalar())
      throw InputError(p.at(item), field, "a map with one key: straight, arc, reverse or stop", "a list or map as the key");
    const std::string kind = item.begin()->first.Scalar();
    const YAML::Node body = item.begin()->second;
    const std::string f = field + "." + kind;
    if (kind == "straight") {
      out.push_back(parseDrive(c, body, false, +1, f));
    } else if (kind == "arc") {
      out.push_back(parseDrive(c, body, true, +1, f));
    } else if (kind == "reverse") {
      out.push_back(parseDrive(c, body, false, -1, f));
    } else if (kind == "stop") {
      Manoeuvre m;
      m.kind = Manoeuvre::Kind::kStop;
      m.where = p.at(body);
      m.field = f;
      YAML::Node d = body;
      if (body.IsMap()) {
        p.keys(body, {"duration"}, f);
        d = p.required(body, "duration", f);
      }
      if (d.IsScalar() && d.Scalar() == "auto") {
        m.auto_duration = true;
      } else {
        m.duration = p.number(d, f + ".duration");
        if (m.duration < 0.0) throw InputError(p.at(d), f + ".duration", "a duration >= 0 s or auto", fmt(m.duration));
        if (m.duration > kMaxStopDuration)
          throw InputError(p.at(d), f + ".duration", "a stop of at most " + fmt(kMaxStopDuration) + " s", fmt(m.duration));
      }
      out.push_back(m);
    } else {
      throw InputError(p.at(item.begin()->first), field, "one of straight, arc, reverse, stop",
                       "unknown manoeuvre '" + kind + "'");
    }
  }
  return out;
}

// Waypoints joined by straights and arcs of turn_radius (fillets): a feasible Ackermann path.
std::vector<Manoeuvre> parseWaypoints(const Context& c, const YAML::Node& n, SE2* start) {
  const Parser& p = c.p;
  p.keys(n, {"turn_radius", "points", "max_speed"}, "waypoints");
  const double R = p.positive(n, "turn_radius", "waypoints", minRadius(c.vehicle));
  if (R < minRadius(c.vehicle) - 1e-9)
    throw InputError(p.at(n["turn_radius"]), "waypoints.turn_radius",
                     "a radius of at least " + fmt(minRadius(c.vehicle)) + " m (the steering limit)", fmt(R));
  const double cap = p.nonNegative(n, "max_speed", "waypoints", 0.0);
  const YAML::Node pts = p.required(n, "points", "waypoints");
  if (!pts.IsSequence() || pts.size() < 2) throw InputError(p.at(pts), "waypoints.points", "a list of at least two [x, y] points");
  std::vector<Eigen::Vector2d> q;
  for (size_t i = 0; i < pts.size(); ++i) {
    const std::string f = "waypoints.points[" + std::to_string(i) + "]";
    if (!pts[i].IsSequence() || pts[i].size() != 2) throw InputError(p.at(pts[i]), f, "[x, y]");
    q.emplace_back(p.number(pts[i][0], f + "[0]"), p.number(pts[i][1], f + "[1]"));
    if (i > 0 && (q[i] - q[i - 1]).norm() < 1e-6) throw InputError(p.at(pts[i]), f, "a point apart from the previous one");
  }
  const size_t k = q.size();
  std::vector<double> heading(k - 1), tangent(k, 0.0), turn(k, 0.0);
  for (size_t i = 0; i + 1 < k; ++i) heading[i] = std::atan2(q[i + 1].y() - q[i].y(), q[i + 1].x() - q[i].x());
  for (size_t i = 1; i + 1 < k; ++i) {
    turn[i] = wrapAngle(heading[i] - heading[i - 1]);
    if (std::abs(turn[i]) > M_PI - 1e-3)
      throw InputError(p.at(pts[i]), "waypoints.points[" + std::to_string(i) + "]", "a turn of less than 180 degrees");
    tangent[i] = R * std::tan(0.5 * std::abs(turn[i]));
  }
  *start = SE2(q[0], heading[0]);
  std::vector<Manoeuvre> out;
  for (size_t i = 0; i + 1 < k; ++i) {
    const double seg = (q[i + 1] - q[i]).norm();
    const double straight = seg - tangent[i] - tangent[i + 1];
    const std::string f = "waypoints.points[" + std::to_string(i + 1) + "]";
    if (straight < -1e-9)
      throw InputError(p.at(pts[i + 1]), f,
                       "waypoints far enough apart for turns of radius " + fmt(R) + " m (the legs need " +
                           fmt(tangent[i] + tangent[i + 1]) + " m)",
                       fmt(seg) + " m");
    if (straight > 1e-9) {
      Manoeuvre m;
      m.length = straight;
      m.max_speed = cap;
      m.where = p.at(pts[i + 1]);
      m.field = f;
      out.push_back(m);
    }
    if (i + 2 < k && std::abs(turn[i + 1]) > 1e-9) {
      Manoeuvre m;
      m.length = R * std::abs(turn[i + 1]);
      m.steering = std::copysign(std::atan(c.vehicle.wheelbase / R), turn[i + 1]);
      m.max_speed = cap;
      m.where = p.at(pts[i + 1]);
      m.field = f + " (turn)";
      out.push_back(m);
    }
  }
  return out;
}

std::string resolve(const std::string& path, const std::string& base_dir) {
  const fs::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// The document's root map; errors name the file and line.
YAML::Node loadRoot(const std::string& yaml_text, const std::string& where) {
  const YAML::Node root = loadYamlDocument(yaml_text, where);
  if (!root.IsMap()) throw InputError(where, "", "a YAML map (docs/scenario-format.md)");
  return root;
}

uint64_t parseSeed(const Parser& p, const YAML::Node& n) {
  const double seed = p.number(n, "seed");
  if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15)
    throw InputError(p.at(n), "seed", "a non-negative integer", fmt(seed));
  return static_cast<uint64_t>(seed);
}

// A scenario without a segmentation_noise block gets the fitted preset.
SegmentationNoise defaultSegmentationNoise() {
  SegmentationNoise g = SegmentationNoise::fromPreset("fitted");
  g.given = false;
  return g;
}

SegmentationNoise parseSegmentationNoiseBlock(const Parser& p, const YAML::Node& n) {
  const std::string f = "segmentation_noise";
  if (!n.IsMap()) throw InputError(p.at(n), f, "a map (a preset and/or the model's fields)", "a scalar or list");
  p.keys(n, {"preset", "boundary_displacement_px", "boundary_correlation_px", "false_obstacle_blobs", "blob_radius_px",
             "missed_thin_width_px", "missed_thin_probability", "flicker", "boundary_range_exponent",
             "boundary_period_frames", "boundary_static_share", "boundary_erosion_limit", "blob_range_exponent"}, f);
  SegmentationNoise g;
  if (n["preset"]) g = SegmentationNoise::fromPreset(p.string(n["preset"], f + ".preset"), p.at(n["preset"]));
  g.given = true;
  g.boundary_displacement_px = p.nonNegative(n, "boundary_displacement_px", f, g.boundary_displacement_px);
  g.boundary_correlation_px = p.nonNegative(n, "boundary_correlation_px", f, g.boundary_correlation_px);
  g.false_obstacle_blobs = p.nonNegative(n, "false_obstacle_blobs", f, g.false_obstacle_blobs);
  g.blob_radius_px = p.nonNegative(n, "blob_radius_px", f, g.blob_radius_px);
  g.missed_thin_width_px = p.nonNegative(n, "missed_thin_width_px", f, g.missed_thin_width_px);
  g.missed_thin_probability = p.nonNegative(n, "missed_thin_probability", f, g.missed_thin_probability);
  g.flicker = p.nonNegative(n, "flicker", f, g.flicker);
  g.boundary_range_exponent = p.nonNegative(n, "boundary_range_exponent", f, g.boundary_range_exponent);
  g.boundary_static_share = p.nonNegative(n, "boundary_static_share", f, g.boundary_static_share);
  g.boundary_erosion_limit = p.nonNegative(n, "boundary_erosion_limit", f, g.boundary_erosion_limit);
  g.blob_range_exponent = p.nonNegative(n, "blob_range_exponent", f, g.blob_range_exponent);
  if (g.blob_range_exponent > 16.0) throw InputError(p.at(n["blob_range_exponent"]), f + ".blob_range_exponent", "a number in [0, 16]", fmt(g.blob_range_exponent));
  if (g.boundary_erosion_limit > 1.0) throw InputError(p.at(n["boundary_erosion_limit"]), f + ".boundary_erosion_limit", "a share in [0, 1]", fmt(g.boundary_erosion_limit));
  const double period = p.numberOr(n, "boundary_period_frames", f, g.boundary_period_frames);
  if (g.boundary_static_share > 1.0) throw InputError(p.at(n["boundary_static_share"]), f + ".boundary_static_share", "a share in [0, 1]", fmt(g.boundary_static_share));
  if (g.missed_thin_probability > 1.0) throw InputError(p.at(n["missed_thin_probability"]), f + ".missed_thin_probability", "a probability in [0, 1]", fmt(g.missed_thin_probability));
  if (g.flicker > 1.0) throw InputError(p.at(n["flicker"]), f + ".flicker", "a value in [0, 1]", fmt(g.flicker));
  if (g.boundary_range_exponent > 4.0) throw InputError(p.at(n["boundary_range_exponent"]), f + ".boundary_range_exponent", "a number in [0, 4]", fmt(g.boundary_range_exponent));
  if (period < 1 || period > 100000 || period != std::floor(period)) throw InputError(p.at(n["boundary_period_frames"]), f + ".boundary_period_frames", "an integer in 1..100000", fmt(period));
  g.boundary_period_frames = static_cast<int>(period);
  // The displacement field's reach is bounded by the noise model (a few sigma); a spread of a
  // whole view is a typing error, not a model.
  if (g.boundary_displacement_px > 100.0) throw InputError(p.at(n["boundary_displacement_px"]), f + ".boundary_displacement_px", "at most 100 px", fmt(g.boundary_displacement_px));
  return g;
}


// A pose {x, y, yaw_deg} (the ego's start, a vehicle actor's).
SE2 parseStart(const Parser& p, const YAML::Node& st, const std::string& field) {
  p.keys(st, {"x", "y", "yaw_deg"}, field);
  return SE2(p.numberOr(st, "x", field, 0.0), p.numberOr(st, "y", field, 0.0), p.numberOr(st, "yaw_deg", field, 0.0) * kDeg);
}

// A limits block's keys and its steering rate, acceleration and deceleration; lateral_accel, whose
// meaning differs between the ego (0: solved for the mean speed) and an actor, is the caller's.
void parseLimits(const Parser& p, const YAML::Node& l, const std::string& field, MotionLimits* limits) {
  p.keys(l, {"max_steering_rate_deg_s", "accel", "decel", "lateral_accel"}, field);
  limits->max_steering_rate = p.positive(l, "max_steering_rate_deg_s", field, limits->max_steering_rate / kDeg) * kDeg;
  limits->accel = p.positive(l, "accel", field, limits->accel);
  limits->decel = p.positive(l, "decel", field, limits->decel);
}

// A number within [lo, hi] (the field's name and the range in the error).
double bounded(const Parser& p, const YAML::Node& m, const std::string& key, const std::string& field, double dflt,
               double lo, double hi, const std::string& what) {
  const double v = p.numberOr(m, key, field, dflt);
  if (v < lo || v > hi) throw InputError(p.at(m[key] ? m[key] : m), Parser::join(field, key), what, fmt(v));
  return v;
}

Perturbations parsePerturbations(const Parser& p, const YAML::Node& n, const Scenario& s) {
  const std::string f = "perturbations";
  p.keys(n, {"seed", "camera_mount", "dropouts", "exposure_steps", "sun_glare", "can", "wheel_slip"}, f);
  Perturbations out;
  out.seed = n["seed"] ? parseSeed(p, n["seed"]) : s.seed;
  out.own_seed = static_cast<bool>(n["seed"]);
  std::set<std::string> cameras;
  std::string camera_list;
  for (const RigCamera& c : s.rig.cameras) {
    cameras.insert(c.name);
    camera_list += (camera_list.empty() ? "" : ", ") + c.name;
  }
  if (const YAML::Node m = n["camera_mount"]) {
    p.map(m, f + ".camera_mount");
    for (const auto& kv : m) {
      const std::string cam = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const std::string cf = f + ".camera_mount." + cam;
      if (!cameras.count(cam))
        throw InputError(p.at(kv.first), f + ".camera_mount", "a camera of the rig (" + camera_list + ")", "'" + cam + "'");
      const YAML::Node e = kv.second;
      p.keys(e, {"roll_deg", "pitch_deg", "yaw_deg", "x", "y", "z", "drift_deg_min"}, cf);
      CameraMountError err;
      err.camera = cam;
      const std::string deg = "an angle within +-10 deg (a camera knocked off its mount, not one turned round)";
      err.rotation_deg = {bounded(p, e, "roll_deg", cf, 0, -10, 10, deg), bounded(p, e, "pitch_deg", cf, 0, -10, 10, deg),
                          bounded(p, e, "yaw_deg", cf, 0, -10, 10, deg)};
      const std::string m_ = "an offset within +-0.2 m";
      err.translation_m = {bounded(p, e, "x", cf, 0, -0.2, 0.2, m_), bounded(p, e, "y", cf, 0, -0.2, 0.2, m_),
                           bounded(p, e, "z", cf, 0, -0.2, 0.2, m_)};
      if (const YAML::Node d = e["drift_deg_min"]) {
        p.keys(d, {"roll", "pitch", "yaw"}, cf + ".drift_deg_min");
        const std::string r = "a drift within +-10 deg per minute";
        err.drift_deg_per_min = {bounded(p, d, "roll", cf + ".drift_deg_min", 0, -10, 10, r),
                                 bounded(p, d, "pitch", cf + ".drift_deg_min", 0, -10, 10, r),
                                 bounded(p, d, "yaw", cf + ".drift_deg_min", 0, -10, 10, r)};
      }
      out.camera_mount.push_back(err);
    }
  }
  if (const YAML::Node d = n["dropouts"]) {
    const std::string df = f + ".dropouts";
    p.keys(d, {"rate", "burst_frames", "kinds", "cameras"}, df);
    out.dropouts.rate = bounded(p, d, "rate", df, 0, 0, 1, "a share of frames in [0, 1]");
    const double burst = bounded(p, d, "burst_frames", df, 1, 1, 10000, "an integer in 1..10000");
    if (burst != std::floor(burst)) throw InputError(p.at(d["burst_frames"]), df + ".burst_frames", "an integer in 1..10000", fmt(burst));
    out.dropouts.burst_frames = static_cast<int>(burst);
    if (const YAML::Node k = d["kinds"]) {
      if (!k.IsSequence() || k.size() == 0)
        throw InputError(p.at(k), df + ".kinds", "a non-empty list of missing, frozen, black", k.IsSequence() ? "[]" : "not a list");
      out.dropouts.kinds.clear();
      for (size_t i = 0; i < k.size(); ++i) {
        const std::string name = p.string(k[i], df + ".kinds[" + std::to_string(i) + "]");
        CameraFault kind = CameraFault::kNone;
        for (CameraFault c : {CameraFault::kMissing, CameraFault::kFrozen, CameraFault::kBlack})
          if (name == cameraFaultName(c)) kind = c;
        if (kind == CameraFault::kNone || std::count(out.dropouts.kinds.begin(), out.dropouts.kinds.end(), kind))
          throw InputError(p.at(k[i]), df + ".kinds[" + std::to_string(i) + "]",
                           "one of missing, frozen, black, each at most once", "'" + name + "'");
        out.dropouts.kinds.push_back(kind);
      }
    }
    if (const YAML::Node c = d["cameras"]) {
      if (!c.IsSequence()) throw InputError(p.at(c), df + ".cameras", "a list of the rig's cameras", "not a list");
      for (size_t i = 0; i < c.size(); ++i) {
        const std::string name = p.string(c[i], df + ".cameras[" + std::to_string(i) + "]");
        if (!cameras.count(name))
          throw InputError(p.at(c[i]), df + ".cameras[" + std::to_string(i) + "]", "a camera of the rig (" + camera_list + ")",
                           "'" + name + "'");
        out.dropouts.cameras.push_back(name);
      }
    }
  }
  if (const YAML::Node e = n["exposure_steps"]) {
    const std::string ef = f + ".exposure_steps";
    p.keys(e, {"period_s", "stops"}, ef);
    out.exposure_steps.period_s = bounded(p, e, "period_s", ef, 0, 0, kMaxStopDuration, "a period in [0, 3600] s (0: off)");
    out.exposure_steps.stops = bounded(p, e, "stops", ef, 0, 0, 4, "a number of stops in [0, 4]");
  }
  if (const YAML::Node g = n["sun_glare"]) {
    const std::string gf = f + ".sun_glare";
    p.keys(g, {"strength", "radius_deg"}, gf);
    out.sun_glare.strength = bounded(p, g, "strength", gf, 0, 0, 10, "a glare in [0, 10] of full scale");
    out.sun_glare.radius_deg = bounded(p, g, "radius_deg", gf, 8, 0.5, 90, "a radius in [0.5, 90] deg");
  }
  if (const YAML::Node c = n["can"]) {
    const std::string cf = f + ".can";
    p.keys(c, {"time_offset_s", "jitter_s"}, cf);
    out.can.time_offset_s = bounded(p, c, "time_offset_s", cf, 0, -0.25, 0.25, "an offset within +-0.25 s");
    const double max_jitter = 1.0 / (6.0 * s.can_hz);  // 3 sigma each way stays within one period: the order holds
    out.can.jitter_s = bounded(p, c, "jitter_s", cf, 0, 0, max_jitter,
                               "a jitter in [0, " + fmt(max_jitter) + "] s (1 / (6 can_hz): the messages keep their order)");
  }
  if (const YAML::Node w = n["wheel_slip"]) {
    if (!w.IsSequence()) throw InputError(p.at(w), f + ".wheel_slip", "a list of {from_s, to_s, slip}", "not a list");
    for (size_t i = 0; i < w.size(); ++i) {
      const std::string wf = f + ".wheel_slip[" + std::to_string(i) + "]";
      p.keys(w[i], {"from_s", "to_s", "slip"}, wf);
      WheelSlip sl;
      sl.from_s = p.nonNegative(w[i], "from_s", wf, 0.0);
      p.required(w[i], "to_s", wf);
      sl.to_s = p.numberOr(w[i], "to_s", wf, 0.0);
      if (!(sl.to_s > sl.from_s)) throw InputError(p.at(w[i]["to_s"]), wf + ".to_s", "a time after from_s", fmt(sl.to_s));
      p.required(w[i], "slip", wf);
      sl.slip = bounded(p, w[i], "slip", wf, 0, -0.5, 1.0, "a slip in [-0.5, 1] (0.1: the wheels read 10 % fast)");
      out.wheel_slip.push_back(sl);
    }
  }
  return out;
}

// The actors' block: vehicles on paths of their own, pedestrians on polylines.
std::vector<ActorSpec> parseActors(const Parser& p, const YAML::Node& n, const Scenario& s, const std::string& base_dir) {
  if (!n.IsSequence()) throw InputError(p.at(n), "actors", "a list of actors (vehicles and pedestrians)", "not a list");
  if (n.size() > 64) throw InputError(p.at(n), "actors", "at most 64 actors", std::to_string(n.size()));
  std::vector<ActorSpec> out;
  std::set<std::string> names;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string f = "actors[" + std::to_string(i) + "]";
    const YAML::Node a = n[i];
    p.map(a, f);
    ActorSpec spec;
    spec.field = f;
    spec.where = p.at(a);
    const std::string kind = p.string(p.required(a, "kind", f), f + ".kind");
    if (kind != "vehicle" && kind != "pedestrian")
      throw InputError(p.at(a["kind"]), f + ".kind", "vehicle or pedestrian", "'" + kind + "'");
    spec.kind = kind == "vehicle" ? ActorSpec::Kind::kVehicle : ActorSpec::Kind::kPedestrian;
    if (spec.kind == ActorSpec::Kind::kVehicle)
      p.keys(a, {"name", "kind", "model", "class", "seed", "start_time_s", "start", "speed", "limits", "path"}, f);
    else
      p.keys(a, {"name", "kind", "model", "class", "seed", "start_time_s", "points", "walking_speed", "gait_bob_m"}, f);
    spec.name = p.string(p.required(a, "name", f), f + ".name");
    checkPathComponent(spec.name, p.at(a["name"]), f + ".name");
    if (!names.insert(spec.name).second)
      throw InputError(p.at(a["name"]), f + ".name", "a name no other actor has", "'" + spec.name + "' twice");
    spec.seed = a["seed"] ? parseSeed(p, a["seed"]) : s.seed;
    spec.start_time_s = p.nonNegative(a, "start_time_s", f, 0.0);
    if (spec.start_time_s > kMaxStopDuration)
      throw InputError(p.at(a["start_time_s"]), f + ".start_time_s", "at most " + fmt(kMaxStopDuration) + " s", fmt(spec.start_time_s));
    spec.model = kind == "vehicle" ? "car" : "pedestrian";
    if (a["model"]) {
      const std::string m = p.string(a["model"], f + ".model");
      if (m == "car" || m == "pedestrian") {
        spec.model = m;
      } else {
        spec.model = resolve(m, base_dir);
        if (!fs::is_regular_file(spec.model))
          throw InputError(p.at(a["model"]), f + ".model", "car, pedestrian or an existing glTF file (.glb, .gltf)",
                           "'" + spec.model + "' (missing)");
      }
    }
    spec.semantic_class = kind == "vehicle" ? SemanticClass::kVehicle : SemanticClass::kPedestrian;
    if (a["class"]) {
      const std::string c = p.string(a["class"], f + ".class");
      const std::optional<SemanticClass> cls = semanticClassFromName(c);
      if (!cls || !standsOnGround(*cls))
        throw InputError(p.at(a["class"]), f + ".class", "the class of something that stands on the ground (vehicle, pedestrian, other_obstacle, ...)",
                         "'" + c + "'");
      spec.semantic_class = *cls;
    }
    if (spec.kind == ActorSpec::Kind::kVehicle) {
      // Its path is checked against a car of its model's proportions (the procedural car's shape).
      const CarShape shape = randomCarShape(spec.seed, static_cast<int>(i));
      spec.vehicle.wheelbase = shape.wheelbase;
      spec.vehicle.length = shape.length;
      spec.vehicle.width = shape.width;
      spec.vehicle.track = shape.width - 0.2;
      spec.vehicle.rear_overhang = shape.rear_overhang;
      spec.vehicle.max_steering_angle_deg = 35.0;
      if (const YAML::Node st = a["start"]) spec.start = parseStart(p, st, f + ".start");
      const YAML::Node sp = p.required(a, "speed", f);
      p.keys(sp, {"max", "mean"}, f + ".speed");
      spec.speed.max_speed = p.positive(sp, "max", f + ".speed", 0.0);
      if (spec.speed.max_speed > 30.0)
        throw InputError(p.at(sp["max"]), f + ".speed.max", "at most 30 m/s", fmt(spec.speed.max_speed));
      if (sp["mean"]) {
        spec.speed.mean_speed = p.positive(sp, "mean", f + ".speed", 0.0);
        if (spec.speed.mean_speed > spec.speed.max_speed)
          throw InputError(p.at(sp["mean"]), f + ".speed.mean", "a speed no higher than speed.max", fmt(spec.speed.mean_speed));
      }
      spec.limits.lateral_accel = 1.0;
      if (const YAML::Node l = a["limits"]) {
        parseLimits(p, l, f + ".limits", &spec.limits);
        spec.limits.lateral_accel = p.positive(l, "lateral_accel", f + ".limits", spec.limits.lateral_accel);
      }
      const Context c{p, spec.vehicle};
      spec.manoeuvres = parsePath(c, p.required(a, "path", f), f + ".path");
      for (const Manoeuvre& m : spec.manoeuvres)
        if (m.kind == Manoeuvre::Kind::kStop && m.auto_duration)
          throw InputError(m.where, m.field, "a stop of a number of seconds (an actor has no mean speed to fill)", "auto");
    } else {
      const YAML::Node pts = p.required(a, "points", f);
      if (!pts.IsSequence() || pts.size() < 2)
        throw InputError(p.at(pts), f + ".points", "a list of at least two [x, y] points", "fewer");
      for (size_t k = 0; k < pts.size(); ++k) {
        const std::string pf = f + ".points[" + std::to_string(k) + "]";
        if (!pts[k].IsSequence() || pts[k].size() != 2) throw InputError(p.at(pts[k]), pf, "a point [x, y]");
        spec.points.emplace_back(p.number(pts[k][0], pf), p.number(pts[k][1], pf));
        if (k > 0 && (spec.points[k] - spec.points[k - 1]).norm() < 1e-3)
          throw InputError(p.at(pts[k]), pf, "a point away from the one before it", "the same point");
      }
      spec.walking_speed = p.positive(a, "walking_speed", f, 1.3);
      if (spec.walking_speed > 3.0)
        throw InputError(p.at(a["walking_speed"]), f + ".walking_speed", "a walking speed of at most 3 m/s", fmt(spec.walking_speed));
      spec.gait_bob_m = p.nonNegative(a, "gait_bob_m", f, 0.03);
      if (spec.gait_bob_m > 0.1)
        throw InputError(p.at(a["gait_bob_m"]), f + ".gait_bob_m", "a bob of at most 0.1 m", fmt(spec.gait_bob_m));
    }
    // A vehicle's path is checked for what it can drive here, not when the first frame renders.
    ActorMotion check(spec);
    out.push_back(spec);
  }
  return out;
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& where,
                       const std::string& base_dir) {
  const Parser p(where);
  const YAML::Node root = loadRoot(yaml_text, where);
  p.keys(root, {"name", "scene", "rig", "seed", "rates", "start", "limits", "speed", "path", "waypoints",
                "noise", "camera", "segmentation_noise", "output", "check_collisions", "perturbations", "actors"},
         "");
  Scenario s;
  s.file = where;
  s.text = yaml_text;
  s.name = root["name"] ? p.string(root["name"], "name") : fs::path(where).stem().string();
  // The name becomes the results tree's <scenario>/ folder.
  checkPathComponent(s.name, root["name"] ? p.at(root["name"]) : where,
                     root["name"] ? "name" : "name (from the file name; set name: to choose one)");

  const YAML::Node scene = p.required(root, "scene", "");
  s.scene_path = resolve(p.string(scene, "scene"), base_dir);
  if (!fs::is_regular_file(s.scene_path))
    throw InputError(p.at(scene), "scene", "an existing scene file (.glb or .gltf)", "'" + s.scene_path + "' (missing)");
  const YAML::Node rig = p.required(root, "rig", "");
  s.rig_path = resolve(p.string(rig, "rig"), base_dir);
  if (!fs::is_regular_file(s.rig_path))
    throw InputError(p.at(rig), "rig", "an existing rig file", "'" + s.rig_path + "' (missing)");
  s.rig = loadRig(s.rig_path);

  if (root["seed"]) s.seed = parseSeed(p, root["seed"]);
  if (const YAML::Node r = root["rates"]) {
    p.keys(r, {"camera_hz", "can_hz"}, "rates");
    s.camera_hz = p.positive(r, "camera_hz", "rates", 25.0);
    s.can_hz = p.positive(r, "can_hz", "rates", 30.0);
    for (const auto& [value, key] : {std::pair{s.camera_hz, "camera_hz"}, std::pair{s.can_hz, "can_hz"}})
      if (!(value >= kMinRateHz && value <= kMaxRateHz))
        throw InputError(p.at(r[key]), std::string("rates.") + key,
                         "a rate from " + fmt(kMinRateHz) + " to " + fmt(kMaxRateHz) + " Hz", fmt(value));
  }
  if (const YAML::Node l = root["limits"]) {
    parseLimits(p, l, "limits", &s.limits);
    s.limits.lateral_accel = p.nonNegative(l, "lateral_accel", "limits", 0.0);
  }
  {
    const YAML::Node sp = p.required(root, "speed", "");
    p.keys(sp, {"max", "mean"}, "speed");
    s.speed_where = p.at(sp);
    const YAML::Node mx = p.required(sp, "max", "speed");
    s.speed.max_speed = p.number(mx, "speed.max");
    if (!(s.speed.max_speed > 0.0)) throw InputError(p.at(mx), "speed.max", "a positive speed", fmt(s.speed.max_speed));
    if (sp["mean"]) {
      s.speed.mean_speed = p.number(sp["mean"], "speed.mean");
      if (!(s.speed.mean_speed > 0.0) || s.speed.mean_speed > s.speed.max_speed)
        throw InputError(p.at(sp["mean"]), "speed.mean", "a positive speed no higher than speed.max", fmt(s.speed.mean_speed));
    }
  }
  const Context c{p, s.rig.vehicle};
  const bool has_path = static_cast<bool>(root["path"]), has_wp = static_cast<bool>(root["waypoints"]);
  if (has_path == has_wp) throw InputError(where, "path", "exactly one of path and waypoints", has_path ? "both" : "neither");
  if (has_path) {
    if (const YAML::Node st = root["start"]) s.start = parseStart(p, st, "start");
    s.manoeuvres = parsePath(c, root["path"]);
  } else {
    if (root["start"]) throw InputError(p.at(root["start"]), "start", "no start with waypoints (the first two points give it)");
    s.manoeuvres = parseWaypoints(c, root["waypoints"], &s.start);
  }
  for (const Manoeuvre& m : s.manoeuvres)
    if (m.max_speed > 0.0 && m.max_speed < 1e-3)
      throw InputError(m.where, m.field + ".max_speed", "a cap of at least 0.001 m/s", fmt(m.max_speed));

  if (const YAML::Node n = root["noise"]) {
    p.keys(n, {"wheel_speed", "steering", "gyro"}, "noise");
    if (const YAML::Node w = n["wheel_speed"]) {
      p.keys(w, {"scale_error", "stddev", "resolution"}, "noise.wheel_speed");
      s.noise.wheel_speed.scale_error = p.numberOr(w, "scale_error", "noise.wheel_speed", 0.0);
      if (std::abs(s.noise.wheel_speed.scale_error) >= 0.5)
        throw InputError(p.at(w["scale_error"]), "noise.wheel_speed.scale_error", "a relative error within +-0.5", fmt(s.noise.wheel_speed.scale_error));
      s.noise.wheel_speed.stddev = p.nonNegative(w, "stddev", "noise.wheel_speed", 0.0);
      s.noise.wheel_speed.resolution = p.nonNegative(w, "resolution", "noise.wheel_speed", 0.0);
    }
    if (const YAML::Node w = n["steering"]) {
      p.keys(w, {"bias_deg", "stddev_deg"}, "noise.steering");
      s.noise.steering.bias = p.numberOr(w, "bias_deg", "noise.steering", 0.0) * kDeg;
      s.noise.steering.stddev = p.nonNegative(w, "stddev_deg", "noise.steering", 0.0) * kDeg;
    }
    if (const YAML::Node w = n["gyro"]) {
      p.keys(w, {"bias_deg_s", "stddev_deg_s"}, "noise.gyro");
      s.noise.gyro.bias = p.numberOr(w, "bias_deg_s", "noise.gyro", 0.0) * kDeg;
      s.noise.gyro.stddev = p.nonNegative(w, "stddev_deg_s", "noise.gyro", 0.0) * kDeg;
    }
  }
  if (const YAML::Node n = root["camera"]) {
    p.keys(n, {"exposure", "vignetting", "full_well", "read_noise", "noise"}, "camera");
    s.camera.exposure = static_cast<float>(p.positive(n, "exposure", "camera", s.camera.exposure));
    s.camera.vignetting = static_cast<float>(p.nonNegative(n, "vignetting", "camera", s.camera.vignetting));
    if (s.camera.vignetting >= 1.0f) throw InputError(p.at(n["vignetting"]), "camera.vignetting", "a value in [0, 1)", fmt(s.camera.vignetting));
    s.camera.full_well = static_cast<float>(p.positive(n, "full_well", "camera", s.camera.full_well));
    s.camera.read_noise = static_cast<float>(p.nonNegative(n, "read_noise", "camera", s.camera.read_noise));
    s.camera.noise = p.boolean(n, "noise", "camera", true);
  }
  s.segmentation_noise = root["segmentation_noise"] ? parseSegmentationNoiseBlock(p, root["segmentation_noise"])
                                                    : defaultSegmentationNoise();
  if (const YAML::Node n = root["output"]) {
    p.keys(n, {"rgb_format", "jpeg_quality", "png_compression", "depth"}, "output");
    if (n["rgb_format"]) {
      s.output.rgb_format = p.string(n["rgb_format"], "output.rgb_format");
      if (s.output.rgb_format != "png" && s.output.rgb_format != "jpg")
        throw InputError(p.at(n["rgb_format"]), "output.rgb_format", "png or jpg", "'" + s.output.rgb_format + "'");
    }
    const double q = p.numberOr(n, "jpeg_quality", "output", 95);
    if (q < 1 || q > 100 || q != std::floor(q)) throw InputError(p.at(n["jpeg_quality"]), "output.jpeg_quality", "an integer in 1..100", fmt(q));
    s.output.jpeg_quality = static_cast<int>(q);
    const double z = p.numberOr(n, "png_compression", "output", 1);
    if (z < 0 || z > 9 || z != std::floor(z)) throw InputError(p.at(n["png_compression"]), "output.png_compression", "an integer in 0..9", fmt(z));
    s.output.png_compression = static_cast<int>(z);
    s.output.depth = p.boolean(n, "depth", "output", false);
  }
  s.check_collisions = p.boolean(root, "check_collisions", "", true);
  if (root["actors"]) s.actors = parseActors(p, root["actors"], s, base_dir);
  if (root["perturbations"]) s.perturbations = parsePerturbations(p, root["perturbations"], s);
  else s.perturbations.seed = s.seed;
  return s;
}

const std::vector<std::string>& SegmentationNoise::presetNames() {
  static const std::vector<std::string> names = {"fitted", "harsh"};
  return names;
}

SegmentationNoise SegmentationNoise::fromPreset(const std::string& name, const std::string& where) {
  SegmentationNoise g;
  g.preset = name;
  g.given = true;
  if (name == "fitted") {
    // `vilivo segmenter fit` of the shipped network on frames 0-799 of outdoor-park, indoor-park,
    // outdoor-navi, indoor-navi and fig8-feature-poor at 320x200, 8 rounds from harsh
    // (docs/segmenters.md, "The noise model's fit"): the network retrained on labels whose ground
    // under an object is the object's, on the scenes with the procedural cars (2026-12-25).
    g.boundary_displacement_px = 2.78;
    g.boundary_range_exponent = 0.51;
    g.boundary_correlation_px = 22.7;
    g.boundary_period_frames = 43;
    g.boundary_static_share = 0.30;
    g.boundary_erosion_limit = 1.00;
    g.flicker = 0.66;
    g.false_obstacle_blobs = 9.54;
    g.blob_radius_px = 7.43;
    g.blob_range_exponent = 6.15;
    g.missed_thin_width_px = 4.0;
    g.missed_thin_probability = 0.63;
  } else if (name == "harsh") {
    g.boundary_displacement_px = 3.0;
    g.boundary_correlation_px = 40.0;
    g.false_obstacle_blobs = 1.5;
    g.blob_radius_px = 6.0;
    g.missed_thin_width_px = 4.0;
    g.missed_thin_probability = 0.3;
    g.flicker = 0.5;
  } else {
    std::string names;
    for (const std::string& n : presetNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(where, "segmentation_noise.preset", "one of " + names, "'" + name + "'");
  }
  return g;
}

SegmentationNoise parseSegmentationNoise(const std::string& yaml_text, const std::string& where, uint64_t* seed) {
  const Parser p(where);
  const YAML::Node root = loadRoot(yaml_text, where);
  if (seed) *seed = root["seed"] ? parseSeed(p, root["seed"]) : 0;
  return root["segmentation_noise"] ? parseSegmentationNoiseBlock(p, root["segmentation_noise"]) : defaultSegmentationNoise();
}

Scenario loadScenario(const std::string& path) {
  const std::string text = readFile(path);
  return parseScenario(text, path, fs::path(path).parent_path().string());
}

Scenario withScenarioField(const Scenario& scenario, const std::string& field, double value) {
  const std::string where = scenario.file + " (with " + field + " = " + fmt(value) + ")";
  YAML::Node root = loadRoot(scenario.text, scenario.file);
  YAML::Node node = root;
  std::string done;
  size_t start = 0;
  while (true) {
    const size_t dot = field.find('.', start);
    std::string seg = field.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const bool last = dot == std::string::npos;
    long index = -1;
    if (const size_t b = seg.find('['); b != std::string::npos) {
      char* end = nullptr;
      index = std::strtol(seg.c_str() + b + 1, &end, 10);
      if (index < 0 || *end != ']' || end[1] != '\0')
        throw InputError(scenario.file, "--sweep", "a field path such as perturbations.dropouts.rate or path[2].arc.radius",
                         "'" + field + "'");
      seg = seg.substr(0, b);
    }
    if (seg.empty() || !node.IsMap())
      throw InputError(scenario.file, "--sweep", "a field path through maps of the scenario (a.b.c, list items as a[i])",
                       "'" + field + "'" + (done.empty() ? "" : " ('" + done + "' is not a map)"));
    done += (done.empty() ? "" : ".") + seg;
    if (index >= 0) {
      const YAML::Node list = node[seg];
      if (!list || !list.IsSequence() || static_cast<size_t>(index) >= list.size())
        throw InputError(scenario.file, "--sweep", "an item the list '" + done + "' has", "'" + field + "'");
      if (last) {
        YAML::Node item = list[static_cast<size_t>(index)];
        item = fmt(value);
        break;
      }
      node.reset(list[static_cast<size_t>(index)]);
      done += "[" + std::to_string(index) + "]";
    } else if (last) {
      node[seg] = fmt(value);
      break;
    } else {
      if (!node[seg]) node[seg] = YAML::Node(YAML::NodeType::Map);
      node.reset(node[seg]);
    }
    start = dot + 1;
  }
  // The name, scene and rig as the scenario resolved them (not the stem of `where`, nor paths
  // relative to a folder the text no longer comes from).
  if (!root["name"]) root["name"] = scenario.name;
  root["scene"] = scenario.scene_path;
  root["rig"] = scenario.rig_path;
  YAML::Emitter out;
  out << root;
  return parseScenario(std::string(out.c_str()) + "\n", where, "");
}

AckermannTrajectory buildTrajectory(const Scenario& s) {
  return AckermannTrajectory(s.start, s.manoeuvres, s.rig.vehicle, s.limits, s.speed,
                             s.speed_where.empty() ? s.file : s.speed_where);
}

std::vector<double> cameraTimes(const Scenario& s, const AckermannTrajectory& trajectory) {
  const double frames = std::floor(trajectory.duration() * s.camera_hz + 1e-9);
  if (!(frames < static_cast<double>(kMaxFrames)))
    throw InputError(s.file, "rates.camera_hz",
                     "at most " + std::to_string(kMaxFrames) + " frames (duration x camera_hz)", fmt(frames + 1));
  const auto n = static_cast<size_t>(frames);
  std::vector<double> t(n + 1);
  for (size_t f = 0; f <= n; ++f) t[f] = static_cast<double>(f) / s.camera_hz;
  return t;
}

}  // namespace vilivo::sim
