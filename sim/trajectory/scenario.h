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
#include "sim/trajectory/actors.h"
#include "sim/trajectory/can_model.h"
#include "sim/perturbation/perturbations.h"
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
// The modelled errors of a free-space network (vilivo/frontend/noisy_segmenter.h). A scenario
// names a preset, fields given beside it override the preset's:
//  - "fitted": fitted to the shipped ONNX network's errors on the committed scenes, which it was
//    not trained on (`vilivo segmenter fit`, docs/segmenters.md): the scenarios' default;
//  - "harsh": the values used before the fit, 4-5x harder on the scan matcher than the network,
//    for stress tests.
struct SegmentationNoise {
  double boundary_displacement_px = 0.0;  // std of the smooth random field moving the boundary
                                          // (at 5 m from the footprint's centre when the
                                          // range exponent is not 0)
  double boundary_correlation_px = 0.0;   // its correlation length along the boundary
  double false_obstacle_blobs = 0.0;      // mean number of spurious obstacle blobs per frame
  double blob_radius_px = 0.0;            // their mean radius
  double blob_range_exponent = 0.0;       // blob centres' area density grows as range^exponent
                                          // (0: uniform)
  double missed_thin_width_px = 0.0;      // obstacles thinner than this may be missed
  double missed_thin_probability = 0.0;   // probability that such an obstacle is missed
  double flicker = 0.0;                   // 0: noise frozen over time, 1: new every frame
  double boundary_range_exponent = 0.0;   // the spread grows as (range / 5 m)^exponent
  int boundary_period_frames = 25;        // the field drifts from one draw to the next over this
  double boundary_static_share = 0.0;     // the share of its variance that never drifts
  double boundary_erosion_limit = 1.0;    // an obstacle's core deeper than this share of its
                                          // depth is never displaced away (1: no limit)
  std::string preset;                     // the preset it started from, "" for none
  bool given = false;                     // the scenario has a segmentation_noise block

  // Throws InputError (field segmentation_noise.preset) for a name not in presetNames().
  static SegmentationNoise fromPreset(const std::string& name, const std::string& where = "");
  static const std::vector<std::string>& presetNames();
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
  Perturbations perturbations;  // none by default
  std::vector<ActorSpec> actors;  // moving vehicles and pedestrians; none by default
};

// `where` names the file in errors; relative scene and rig paths are resolved against `base_dir`.
// The rig is loaded (it bounds the steering); the scene is only checked to exist.
Scenario parseScenario(const std::string& yaml_text, const std::string& where,
                       const std::string& base_dir);
Scenario loadScenario(const std::string& path);

// The scenario with one field of its YAML set to `value` (a sweep's point): `field` is a path
// through its maps, list items as name[i] (perturbations.camera_mount.front.yaw_deg,
// perturbations.dropouts.rate, noise.gyro.bias_deg_s, path[2].arc.radius); maps on the way are
// made where the scenario has none. The text is parsed again with every check, errors naming the
// file and the field's value. Throws InputError (field --sweep) for a path that does not fit.
Scenario withScenarioField(const Scenario& scenario, const std::string& field, double value);

// Only the seed and the segmentation_noise block of a scenario's text (as a dataset's
// scenario.yaml holds it, whose scene and rig paths no longer resolve). Same checks and errors as
// parseScenario for those keys.
SegmentationNoise parseSegmentationNoise(const std::string& yaml_text, const std::string& where, uint64_t* seed);

// The trajectory of the scenario (throws InputError for an infeasible speed profile).
AckermannTrajectory buildTrajectory(const Scenario& scenario);

// The camera frame times, f / camera_hz for f = 0 .. floor(duration * camera_hz).
std::vector<double> cameraTimes(const Scenario& scenario, const AckermannTrajectory& trajectory);

}  // namespace vilivo::sim
