// The vehicle's motion: an exact Ackermann (bicycle) trajectory from a list of manoeuvres.
//
// Geometry. Each drive manoeuvre holds the steering angle delta constant over its length, so the
// rear axle centre drives an exact arc of curvature kappa = tan(delta) / wheelbase and the pose
// after a distance u is  T * SE2::exp({d u, 0, d u kappa})  (d = +1 forward, -1 reverse): closed
// form, no numerical integration. Where the steering changes between two manoeuvres driven
// without stopping, the wheels turn within the steering-rate limit: a transition centred on the
// junction, of length wheelbase * |kappa_b - kappa_a| * max_speed / max_steering_rate, half taken
// from each manoeuvre, along which the curvature grows linearly with distance (a clothoid, driven
// as a staircase of ~1 cm exact arcs). It keeps the total heading change and the total length
// (the sum of the manoeuvres' lengths). Where the direction changes, or at a stop, the wheels turn at standstill.
//
// Speed. The manoeuvres between stops (and direction changes) form runs, each starting and ending
// at rest. On a 1 cm grid of each run the speed limit is the least of the target maximum speed, a
// manoeuvre's own cap and sqrt(lateral_accel / |kappa|); a forward and a backward pass under the
// acceleration and deceleration limits give v(s), constant acceleration between grid nodes, so
// the time at s and the distance at t are closed form too. When a target mean speed is given, the
// extra time goes to the stops marked `auto` or, without any, the lateral-acceleration limit is
// solved for (bisection) unless the scenario fixes it.
#pragma once

#include <string>
#include <vector>

#include "vilivo/core/rig.h"
#include "vilivo/core/se2.h"

namespace vilivo::sim {

struct Manoeuvre {
  enum class Kind { kDrive, kStop };
  Kind kind = Kind::kDrive;
  double length = 0.0;       // drive: metres, > 0
  double steering = 0.0;     // drive: rad, positive left
  int direction = +1;        // drive: +1 forward, -1 reverse
  double max_speed = 0.0;    // drive: a cap on this manoeuvre, m/s (0: none)
  double duration = 0.0;     // stop: seconds
  bool auto_duration = false;  // stop: the duration is solved for the target mean speed
  std::string where;         // "file:line", for errors
  std::string field;         // "path.manoeuvres[3]", for errors
};

struct MotionLimits {
  double max_steering_rate = 0.6;  // rad/s at the front wheel
  double accel = 0.5;              // m/s^2
  double decel = 0.5;              // m/s^2
  double lateral_accel = 0.0;      // m/s^2; 0: solved for the mean speed (or 1.0 without one)
};

struct SpeedTargets {
  double max_speed = 1.0;   // m/s, reached on the longest run that allows it
  double mean_speed = 0.0;  // m/s, length / duration; 0: whatever the limits give
};

// The true state of the vehicle at one instant.
struct VehicleState {
  double t = 0.0;
  SE2 pose;             // T_W_B on the ground
  double speed = 0.0;   // signed, m/s, of the rear axle centre
  double steering = 0.0;  // rad
  double yaw_rate = 0.0;  // rad/s
  double distance = 0.0;  // metres driven since the start (unsigned)
};

class AckermannTrajectory final {
 public:
  // Throws InputError (naming the manoeuvre's file:line and field) for a steering angle beyond
  // the vehicle's limit, a manoeuvre too short for its steering transition, or an infeasible speed
  // profile (max speed never reached, mean speed out of reach). `where` names the scenario file.
  AckermannTrajectory(const SE2& start, const std::vector<Manoeuvre>& manoeuvres,
                      const VehicleParams& vehicle, const MotionLimits& limits,
                      const SpeedTargets& targets, const std::string& where);

  double duration() const { return duration_; }
  double length() const { return length_; }
  double maxSpeed() const { return max_speed_; }
  double meanSpeed() const { return duration_ > 0 ? length_ / duration_ : 0.0; }
  double lateralAccel() const { return lateral_accel_; }  // the limit used (solved or given)

  // The state at time t in [0, duration()] (clamped).
  VehicleState state(double t) const;
  // Poses every `step` metres of path and at every stop, with the time: for collision checks.
  std::vector<VehicleState> samplesAlongPath(double step) const;
  // The manoeuvre (its field, e.g. "path.manoeuvres[3]") driven at time t.
  std::string manoeuvreAt(double t) const;

 private:
  struct Piece {
    double length;
    double steering;
    double curvature;
    double s0;     // distance from the start of its run
    SE2 start;     // pose at the start of the piece
    int manoeuvre;  // index into the input manoeuvres
  };
  struct Run {
    int direction = +1;
    std::vector<Piece> pieces;
    double length = 0.0;
    double h = 0.0;                 // grid step
    std::vector<double> v;          // speed at the grid nodes (unsigned)
    std::vector<double> t;          // time at the grid nodes, from the run's start
    double t_start = 0.0;           // absolute
    double distance_start = 0.0;    // metres driven before the run
  };
  struct Dwell {
    double t_start = 0.0, duration = 0.0;
    double steering_from = 0.0, steering_to = 0.0;
    SE2 pose;
    double distance = 0.0;
    int manoeuvre = -1;  // the stop manoeuvre, or -1 for a direction change
    bool auto_duration = false;
    double min_duration = 0.0;  // to turn the wheels
  };
  // The timeline alternates: dwell 0 (possibly empty), run 0, dwell 1, run 1, ..., dwell n.
  void buildProfile(Run* run, double lateral_accel, double max_speed) const;
  void layOut();  // absolute times from the run profiles and dwell durations
  SE2 poseInRun(const Run& run, double s, double* steering, double* curvature,
                int* manoeuvre) const;

  std::vector<Manoeuvre> manoeuvres_;
  VehicleParams vehicle_;
  MotionLimits limits_;
  std::vector<Run> runs_;
  std::vector<Dwell> dwells_;  // runs_.size() + 1
  double duration_ = 0.0, length_ = 0.0, max_speed_ = 0.0, lateral_accel_ = 0.0;
};

}  // namespace vilivo::sim
