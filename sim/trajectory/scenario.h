// A scenario file (docs/scenario-format.md): a scene, a rig, a seed, the rates, the path as
// manoeuvres or waypoints, the speed profile, the sensor noise and the render settings. Parsing
// is strict: an unknown key, a negative speed, a steering angle beyond the vehicle's limit, a
// missing scene or rig is an InputError naming the file, the line and the field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/trajectory/ackermann_path.h"
#include "sim/trajectory/can_model.h"
#include "sim/render/sensor_model.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se2.h"

namespace vilivo::sim {

// Limits on what sizes memory and loops, checked when a scenario is read (a clear error instead of
// an allocation that fails or a render that never ends).
inline constexpr double kMinRateHz = 0.1;
inline constexpr double kMaxRateHz = 1000.0;
inline constexpr double kMaxManoeuvreLength = 10000.0;  // m
inline constexpr double kMaxStopDuration = 3600.0;      // s
inline constexpr size_t kMaxFrames = 10000000;


// Parameters of the front end's noisy segmentation model (issue 5); the simulator only carries
// them. Units: bird's-eye pixels, frames.
struct SegmentationNoise {
  double boundary_displacement_px = 0.0;  // std of the smooth random field moving the boundary
  double boundary_correlation_px = 0.0;   // its correlation length along the boundary
  double false_obstacle_blobs = 0.0;      // mean number of spurious obstacle blobs per frame
  double blob_radius_px = 0.0;            // their mean radius
  double missed_thin_width_px = 0.0;      // obstacles thinner than this may be missed
  double missed_thin_probability = 0.0;   // probability that such an obstacle is missed
  double flicker = 0.0;                   // 0: noise frozen over time, 1: new every frame
  bool given = false;                     // the scenario has a segmentation_noise block
};

struct OutputSettings {
  std::string rgb_format = "png";  // "png" or "jpg"
  int jpeg_quality = 95;
  int png_compression = 1;  // zlib level 0-9 for every PNG
  bool depth = false;       // also write 16-bit range images
};

struct Scenario {
  std::string file;        // the scenario file, as given
  std::string text;        // its content (hashed into the dataset's manifest)
  std::string name;        // `name:` or the file's stem
  std::string scene_path;  // resolved against the scenario's folder
  std::string rig_path;
  Rig rig;
  uint64_t seed = 0;
  double camera_hz = 25.0;
  double can_hz = 30.0;
  SE2 start;
  std::vector<Manoeuvre> manoeuvres;
  MotionLimits limits;
  SpeedTargets speed;
  std::string speed_where;  // file:line of `speed`, for profile errors
  CanNoise noise;
  SensorModel camera;
  SegmentationNoise segmentation_noise;
  OutputSettings output;
  bool check_collisions = true;
};

// `where` names the file in errors; relative scene and rig paths are resolved against `base_dir`.
// The rig is loaded (it bounds the steering); the scene is only checked to exist.
Scenario parseScenario(const std::string& yaml_text, const std::string& where,
                       const std::string& base_dir);
Scenario loadScenario(const std::string& path);

// Only the seed and the segmentation_noise block of a scenario's text (as a dataset's
// scenario.yaml holds it, whose scene and rig paths no longer resolve). Same checks and errors as
// parseScenario for those keys.
SegmentationNoise parseSegmentationNoise(const std::string& yaml_text, const std::string& where, uint64_t* seed);

// The trajectory of the scenario (throws InputError for an infeasible speed profile).
AckermannTrajectory buildTrajectory(const Scenario& scenario);

// The camera frame times, f / camera_hz for f = 0 .. floor(duration * camera_hz).
std::vector<double> cameraTimes(const Scenario& scenario, const AckermannTrajectory& trajectory);

}  // namespace vilivo::sim
