#include "sim/trajectory/ackermann_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr double kGrid = 0.01;        // speed-profile grid step, metres
constexpr double kStairStep = 0.01;   // steering-transition staircase step, metres

std::string fmtFixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

AckermannTrajectory::AckermannTrajectory(const SE2& start, const std::vector<Manoeuvre>& manoeuvres,
                                         const VehicleParams& vehicle, const MotionLimits& limits,
                                         const SpeedTargets& targets, const std::string& where)
    : manoeuvres_(manoeuvres), vehicle_(vehicle), limits_(limits) {
  VILIVO_CHECK(vehicle.wheelbase > 0.0);
  VILIVO_CHECK(limits.max_steering_rate > 0.0 && limits.accel > 0.0 && limits.decel > 0.0);
  if (!(targets.max_speed > 0.0))
    throw InputError(where, "speed.max", "a positive speed", fmtFixed(targets.max_speed));
  const double max_steer = vehicle.maxSteeringAngle();
  const double V = targets.max_speed;

  bool any_drive = false;
  double steering = 0.0;
  for (const Manoeuvre& m : manoeuvres_) {
    if (m.kind != Manoeuvre::Kind::kDrive) continue;
    if (!any_drive) steering = m.steering;  // the wheels are set before the start
    any_drive = true;
    if (std::abs(m.steering) > max_steer + 1e-12)
      throw InputError(m.where, m.field + ".steering",
                       "a steering angle within the vehicle's limit of " +
                           fmtFixed(vehicle.max_steering_angle_deg, 1) + " deg",
                       fmtFixed(m.steering * 180.0 / M_PI, 2) + " deg");
    if (!(m.length > 0.0)) throw InputError(m.where, m.field + ".length", "a positive length", fmtFixed(m.length));
  }
  if (!any_drive) throw InputError(where, "path", "at least one drive manoeuvre", "none");

  dwells_.emplace_back();
  dwells_.back().steering_from = dwells_.back().steering_to = steering;
  Run run;
  int prev_index = -1;
  auto close_run = [&] {
    if (run.pieces.empty()) return;
    runs_.push_back(run);
    run = Run();
    dwells_.emplace_back();
    dwells_.back().steering_from = dwells_.back().steering_to = steering;
  };
  for (size_t i = 0; i < manoeuvres_.size(); ++i) {
    const Manoeuvre& m = manoeuvres_[i];
    if (m.kind == Manoeuvre::Kind::kStop) {
      close_run();
      Dwell& d = dwells_.back();
      d.duration += m.duration;
      d.auto_duration = d.auto_duration || m.auto_duration;
      if (d.manoeuvre < 0) d.manoeuvre = static_cast<int>(i);
      continue;
    }
    if (!run.pieces.empty() && run.direction != m.direction) close_run();
    const double kappa_of = 1.0 / vehicle.wheelbase;
    auto add_piece = [&](double len, double steer) {
      Piece p;
      p.length = len;
      p.steering = steer;
      p.curvature = std::tan(steer) * kappa_of;
      p.s0 = run.length;
      p.manoeuvre = static_cast<int>(i);
      run.pieces.push_back(p);
      run.length += len;
    };
    if (run.pieces.empty()) {
      // At standstill: the wheels turn during the dwell before the run.
      run.direction = m.direction;
      Dwell& d = dwells_.back();
      d.steering_to = m.steering;
      d.min_duration = std::abs(m.steering - d.steering_from) / limits.max_steering_rate;
      if (d.manoeuvre < 0) d.manoeuvre = static_cast<int>(i);
      add_piece(m.length, m.steering);
    } else if (std::abs(m.steering - steering) > 1e-12) {
      // A transition centred on the junction: curvature linear in distance (a staircase of short
      // arcs), half taken from the end of the previous manoeuvre and half from this one, so the
      // heading change of both is kept. Its length bounds the steering rate at max speed:
      // d delta / dt = wheelbase / (1 + (wheelbase kappa)^2) * d kappa / ds * v <= wheelbase |dk| / l * V.
      const double ka = std::tan(steering) / vehicle.wheelbase, kb = std::tan(m.steering) / vehicle.wheelbase;
      const double transition = vehicle.wheelbase * std::abs(kb - ka) * V / limits.max_steering_rate;
      Piece& last = run.pieces.back();
      const Manoeuvre& prev = manoeuvres_[last.manoeuvre];
      if (last.length < 0.5 * transition - 1e-9 || last.steering != steering)
        throw InputError(prev.where, prev.field + ".length",
                         "at least " + fmtFixed(0.5 * transition) + " m of constant steering at its end to turn the wheels from " +
                             fmtFixed(steering * 180 / M_PI, 1) + " to " + fmtFixed(m.steering * 180 / M_PI, 1) +
                             " deg at the steering-rate limit (or a stop after it)",
                         fmtFixed(prev.length));
      if (m.length < 0.5 * transition - 1e-9)
        throw InputError(m.where, m.field + ".length",
                         "at least " + fmtFixed(0.5 * transition) + " m to turn the wheels from " +
                             fmtFixed(steering * 180 / M_PI, 1) + " to " + fmtFixed(m.steering * 180 / M_PI, 1) +
                             " deg at the steering-rate limit (or a stop before it)",
                         fmtFixed(m.length));
      last.length -= 0.5 * transition;
      run.length -= 0.5 * transition;
      if (last.length < 1e-12) {
        run.length -= last.length;
        run.pieces.pop_back();
      }
      const int n = std::max(2, 2 * static_cast<int>(std::ceil(0.5 * transition / kStairStep - 1e-9)));
      for (int k = 0; k < n; ++k) {
        const double kappa = ka + (kb - ka) * (k + 0.5) / n;
        add_piece(transition / n, std::atan(vehicle.wheelbase * kappa));
        if (k < n / 2) run.pieces.back().manoeuvre = prev_index;
      }
      if (m.length - 0.5 * transition > 1e-12) add_piece(m.length - 0.5 * transition, m.steering);
    } else {
      add_piece(m.length, m.steering);
    }
    steering = m.steering;
    prev_index = static_cast<int>(i);
  }
  close_run();
  // The last close_run left an empty dwell after the last run; trailing stops extended it.

  // Piece start poses, carried across runs.
  SE2 pose = start;
  double distance = 0.0;
  for (size_t r = 0; r < runs_.size(); ++r) {
    Run& R = runs_[r];
    dwells_[r].pose = pose;
    dwells_[r].distance = distance;
    R.distance_start = distance;
    for (Piece& p : R.pieces) {
      p.start = pose;
      const double u = R.direction * p.length;
      pose = pose * SE2::exp({u, 0.0, u * p.curvature});
    }
    distance += R.length;
  }
  dwells_.back().pose = pose;
  dwells_.back().distance = distance;
  length_ = distance;

  // Speed profiles, with the mean-speed solve.
  auto build_all = [&](double a_lat) {
    for (Run& R : runs_) buildProfile(&R, a_lat, V);
  };
  auto moving_time = [&] {
    double T = 0.0;
    for (const Run& R : runs_) T += R.t.back();
    return T;
  };
  auto fixed_dwell_time = [&] {
    double T = 0.0;
    for (const Dwell& d : dwells_) T += std::max(d.duration, d.min_duration);
    return T;
  };
  const int n_auto = static_cast<int>(std::count_if(dwells_.begin(), dwells_.end(),
                                                    [](const Dwell& d) { return d.auto_duration; }));
  for (Dwell& d : dwells_) d.duration = std::max(d.duration, d.min_duration);
  lateral_accel_ = limits.lateral_accel > 0.0 ? limits.lateral_accel : 1.0;
  if (targets.mean_speed > 0.0) {
    const double T_target = length_ / targets.mean_speed;
    if (n_auto > 0) {
      build_all(lateral_accel_);
      const double extra = T_target - moving_time() - fixed_dwell_time();
      if (extra < 0.0)
        throw InputError(where, "speed.mean",
                         "a mean speed the limits allow (at most " +
                             fmtFixed(length_ / (moving_time() + fixed_dwell_time())) + " m/s)",
                         fmtFixed(targets.mean_speed));
      for (Dwell& d : dwells_)
        if (d.auto_duration) d.duration += extra / n_auto;
    } else if (limits.lateral_accel <= 0.0) {
      auto mean_at = [&](double a) {
        build_all(a);
        return length_ / (moving_time() + fixed_dwell_time());
      };
      double lo = std::log(1e-4), hi = std::log(50.0);
      const double m_hi = mean_at(std::exp(hi)), m_lo = mean_at(std::exp(lo));
      if (m_hi < targets.mean_speed * (1.0 - 1e-6) || m_lo > targets.mean_speed * (1.0 + 1e-6))
        throw InputError(where, "speed.mean",
                         "a mean speed reachable by changing the lateral acceleration (between " +
                             fmtFixed(m_lo) + " and " + fmtFixed(m_hi) +
                             " m/s; add stops with duration auto, or change max speed)",
                         fmtFixed(targets.mean_speed));
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (mean_at(std::exp(mid)) < targets.mean_speed ? lo : hi) = mid;
      }
      lateral_accel_ = std::exp(0.5 * (lo + hi));
      build_all(lateral_accel_);
    } else {
      build_all(lateral_accel_);
      const double mean = length_ / (moving_time() + fixed_dwell_time());
      if (std::abs(mean - targets.mean_speed) > 0.005 * targets.mean_speed)
        throw InputError(where, "speed.mean",
                         "a mean speed the fixed limits give (" + fmtFixed(mean) +
                             " m/s; drop speed.lateral_accel or add stops with duration auto)",
                         fmtFixed(targets.mean_speed));
    }
  } else {
    build_all(lateral_accel_);
  }
  max_speed_ = 0.0;
  for (const Run& R : runs_)
    for (double v : R.v) max_speed_ = std::max(max_speed_, v);
  if (max_speed_ < V * (1.0 - 1e-3))
    throw InputError(where, "speed.max",
                     "a max speed that some stretch of the path is long and straight enough to "
                     "reach (it reaches " + fmtFixed(max_speed_) + " m/s)",
                     fmtFixed(V));
  layOut();
}

void AckermannTrajectory::buildProfile(Run* run, double lateral_accel, double max_speed) const {
  const int n = std::max(2, static_cast<int>(std::ceil(run->length / kGrid - 1e-9)));
  run->h = run->length / n;
  std::vector<double> lim(n + 1, max_speed);
  auto limit_of = [&](const Piece& p) {
    double l = max_speed;
    const Manoeuvre& m = manoeuvres_[p.manoeuvre];
    if (m.max_speed > 0.0) l = std::min(l, m.max_speed);
    if (std::abs(p.curvature) > 1e-12) l = std::min(l, std::sqrt(lateral_accel / std::abs(p.curvature)));
    return l;
  };
  // Each piece limits the nodes it touches (a node on a boundary takes the lower of both).
  for (const Piece& p : run->pieces) {
    const double l = limit_of(p);
    const int i0 = std::max(0, static_cast<int>(std::floor(p.s0 / run->h)));
    const int i1 = std::min(n, static_cast<int>(std::ceil((p.s0 + p.length) / run->h)));
    for (int i = i0; i <= i1; ++i) lim[i] = std::min(lim[i], l);
  }
  std::vector<double>& v = run->v;
  v.assign(n + 1, 0.0);
  for (int i = 1; i < n; ++i) v[i] = std::min(lim[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * limits_.accel * run->h));
  v[n] = 0.0;
  for (int i = n - 1; i >= 1; --i)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * limits_.decel * run->h));
  run->t.assign(n + 1, 0.0);
  for (int i = 0; i < n; ++i) run->t[i + 1] = run->t[i] + 2.0 * run->h / (v[i] + v[i + 1]);
}

void AckermannTrajectory::layOut() {
  double t = 0.0;
  for (size_t r = 0; r < runs_.size(); ++r) {
    dwells_[r].t_start = t;
    t += dwells_[r].duration;
    runs_[r].t_start = t;
    t += runs_[r].t.back();
  }
  dwells_.back().t_start = t;
  t += dwells_.back().duration;
  duration_ = t;
}

SE2 AckermannTrajectory::poseInRun(const Run& run, double s, double* steering, double* curvature,
                                   int* manoeuvre) const {
  auto it = std::upper_bound(run.pieces.begin(), run.pieces.end(), s,
                             [](double x, const Piece& p) { return x < p.s0; });
  const Piece& p = it == run.pieces.begin() ? run.pieces.front() : *std::prev(it);
  const double u = run.direction * std::clamp(s - p.s0, 0.0, p.length);
  if (steering) *steering = p.steering;
  if (curvature) *curvature = p.curvature;
  if (manoeuvre) *manoeuvre = p.manoeuvre;
  return p.start * SE2::exp({u, 0.0, u * p.curvature});
}

VehicleState AckermannTrajectory::state(double t) const {
  t = std::clamp(t, 0.0, duration_);
  VehicleState st;
  st.t = t;
  for (size_t r = 0; r <= runs_.size(); ++r) {
    const Dwell& d = dwells_[r];
    const bool last = r == runs_.size();
    if (last || t < runs_[r].t_start) {
      st.pose = d.pose;
      st.distance = d.distance;
      const double delta = d.steering_to - d.steering_from;
      const double turned = std::min(std::abs(delta), limits_.max_steering_rate * std::max(0.0, t - d.t_start));
      st.steering = d.steering_from + std::copysign(turned, delta);
      return st;
    }
    const Run& R = runs_[r];
    const double tr = t - R.t_start;
    if (tr > R.t.back()) continue;
    const int n = static_cast<int>(R.v.size()) - 1;
    int i = static_cast<int>(std::upper_bound(R.t.begin(), R.t.end(), tr) - R.t.begin()) - 1;
    i = std::clamp(i, 0, n - 1);
    const double tau = tr - R.t[i];
    const double v0 = R.v[i], v1 = R.v[i + 1];
    const double a = (v1 * v1 - v0 * v0) / (2.0 * R.h);
    const double s = std::min(i * R.h + v0 * tau + 0.5 * a * tau * tau, (i + 1) * R.h);
    const double v = std::max(0.0, v0 + a * tau);
    double kappa = 0.0;
    st.pose = poseInRun(R, s, &st.steering, &kappa, nullptr);
    st.speed = R.direction * v;
    st.yaw_rate = st.speed * kappa;
    st.distance = R.distance_start + s;
    return st;
  }
  return st;
}

std::vector<VehicleState> AckermannTrajectory::samplesAlongPath(double step) const {
  VILIVO_CHECK(step > 0.0);
  std::vector<VehicleState> out;
  for (size_t r = 0; r < runs_.size(); ++r) {
    const Dwell& d = dwells_[r];
    VehicleState ds;
    ds.t = d.t_start;
    ds.pose = d.pose;
    ds.distance = d.distance;
    out.push_back(ds);
    const Run& R = runs_[r];
    const int m = std::max(1, static_cast<int>(std::ceil(R.length / step)));
    for (int k = 1; k <= m; ++k) {
      const double s = R.length * k / m;
      const int n = static_cast<int>(R.v.size()) - 1;
      const int i = std::clamp(static_cast<int>(s / R.h), 0, n - 1);
      const double ds_cell = s - i * R.h;
      const double v0 = R.v[i], v1 = R.v[i + 1];
      const double a = (v1 * v1 - v0 * v0) / (2.0 * R.h);
      const double root = std::sqrt(std::max(0.0, v0 * v0 + 2.0 * a * ds_cell));
      const double tau = (v0 + root) > 0 ? 2.0 * ds_cell / (v0 + root) : 0.0;
      VehicleState st;
      st.t = R.t_start + R.t[i] + tau;
      double kappa = 0.0;
      st.pose = poseInRun(R, s, &st.steering, &kappa, nullptr);
      st.speed = R.direction * std::min(root, std::max(v0, v1));
      st.yaw_rate = st.speed * kappa;
      st.distance = R.distance_start + s;
      out.push_back(st);
    }
  }
  return out;
}

std::string AckermannTrajectory::manoeuvreAt(double t) const {
  t = std::clamp(t, 0.0, duration_);
  for (size_t r = 0; r <= runs_.size(); ++r) {
    const Dwell& d = dwells_[r];
    if (r == runs_.size() || t < runs_[r].t_start)
      return d.manoeuvre >= 0 ? manoeuvres_[d.manoeuvre].field : "path";
    const Run& R = runs_[r];
    if (t - R.t_start > R.t.back()) continue;
    const VehicleState st = state(t);
    int m = -1;
    poseInRun(R, st.distance - R.distance_start, nullptr, nullptr, &m);
    return manoeuvres_[m].field;
  }
  return "path";
}

}  // namespace vilivo::sim
