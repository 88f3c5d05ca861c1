// Tests of scenario files: the paper's Table I from the committed scenarios' ground truth, the
// Fig. 8 hard cases' geometry, and strict parsing (errors name file:line and the field).
#include "sim/trajectory/scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/trajectory/collision.h"
#include "sim/scene/gltf_loader.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

struct TableRow {
  const char* name;
  double length, mean, max;
};

// Length, mean and max speed measured on the ground truth sampled at the camera frames, as an
// evaluation tool would: chords between consecutive poses, speed by finite differences.
TEST(Scenario, PaperSequencesMatchTableI) {
  const TableRow rows[] = {{"outdoor-park", 37.12, 0.30, 0.71},
                           {"outdoor-navi", 198.50, 0.68, 0.97},
                           {"indoor-park", 69.90, 0.52, 1.15},
                           {"indoor-navi", 128.38, 0.64, 0.96}};
  for (const TableRow& row : rows) {
    SCOPED_TRACE(row.name);
    const Scenario s = loadScenario(std::string("scenes/scenarios/") + row.name + ".yaml");
    const AckermannTrajectory t = buildTrajectory(s);
    const std::vector<double> times = cameraTimes(s, t);
    double length = 0.0, vmax = 0.0;
    bool reverses = false;
    int turns = 0;
    double turned = 0.0;
    SE2 prev = t.state(times[0]).pose;
    for (size_t i = 1; i < times.size(); ++i) {
      const SE2 p = t.state(times[i]).pose;
      const SE2 rel = prev.inverse() * p;
      const double d = rel.translation().norm();
      length += d;
      vmax = std::max(vmax, d / (times[i] - times[i - 1]));
      reverses |= rel.x() < -1e-6;
      turned += rel.theta();
      if (std::abs(turned) > 80.0 * M_PI / 180.0) {
        ++turns;
        turned = 0.0;
      }
      prev = p;
    }
    const double mean = length / (times.back() - times.front());
    EXPECT_NEAR(length, row.length, 0.01 * row.length);
    EXPECT_NEAR(mean, row.mean, 0.01 * row.mean);
    EXPECT_NEAR(vmax, row.max, 0.01 * row.max);
    const bool park = std::string(row.name).find("park") != std::string::npos;
    if (park) {
      EXPECT_TRUE(reverses) << "a park sequence reverses into a bay";
    } else {
      EXPECT_GE(turns, 4) << "a navi sequence turns at least four times";
    }
    // And the path is clear of the scene's obstacles.
    EXPECT_NO_THROW(checkTrajectoryCollisions(t, ObstacleMap(loadGltfScene(s.scene_path)), s.rig.vehicle, s.file));
  }
}

TEST(Scenario, Fig8HardCases) {
  {
    // Scan-poor: for most of the path nothing stands within 7.6 m of the footprint.
    const Scenario s = loadScenario("scenes/scenarios/fig8-scan-poor.yaml");
    const AckermannTrajectory t = buildTrajectory(s);
    const ObstacleMap obstacles(loadGltfScene(s.scene_path));
    int open = 0, all = 0;
    for (const auto& st : t.samplesAlongPath(0.5)) {
      ++all;
      open += obstacles.clearance(st.pose, s.rig.vehicle, 7.6) >= 7.6;
    }
    EXPECT_GE(open, 0.8 * all);
  }
  {
    // Feature-poor: walls and cars within 3 m all along.
    const Scenario s = loadScenario("scenes/scenarios/fig8-feature-poor.yaml");
    const AckermannTrajectory t = buildTrajectory(s);
    const ObstacleMap obstacles(loadGltfScene(s.scene_path));
    for (const auto& st : t.samplesAlongPath(0.5)) EXPECT_LT(obstacles.clearance(st.pose, s.rig.vehicle, 7.6), 3.0);
  }
}

const char* kHeader = R"(scene: ../outdoor-lot.glb
rig: ../rigs/default-640x400.yaml
seed: 3
speed: {max: 1.0}
)";

// The error a scenario text raises (base dir scenes/scenarios), or fails.
InputError errorOf(const std::string& text) {
  try {
    const Scenario s = parseScenario(text, "bad.yaml", "scenes/scenarios");
    buildTrajectory(s);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", "", "");
}

TEST(Scenario, ParsesManoeuvresAndNoise) {
  const Scenario s = parseScenario(std::string(kHeader) + R"(noise:
  wheel_speed: {scale_error: 0.02, stddev: 0.01}
  gyro: {bias_deg_s: 0.5}
path:
  - straight: 5
  - arc: {radius: -6, angle_deg: 90}
  - arc: {steering_deg: 20, length: 4}
  - stop: 1.5
  - reverse: {length: 3, max_speed: 0.3}
  - stop: auto
)", "ok.yaml", "scenes/scenarios");
  ASSERT_EQ(s.manoeuvres.size(), 6u);
  EXPECT_NEAR(s.manoeuvres[1].length, 6 * M_PI / 2, 1e-12);
  EXPECT_LT(s.manoeuvres[1].steering, 0.0);
  EXPECT_NEAR(s.manoeuvres[2].steering, 20 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.manoeuvres[4].direction, -1);
  EXPECT_TRUE(s.manoeuvres[5].auto_duration);
  EXPECT_NEAR(s.noise.gyro.bias, 0.5 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.camera_hz, 25.0);
  EXPECT_EQ(s.can_hz, 30.0);
}

// perturbations: every block read into its fields; the seed is the scenario's unless the block
// gives one; none by default.
TEST(Scenario, ParsesPerturbations) {
  const std::string route = "path:\n  - straight: 5\n";
  const Scenario none = parseScenario(std::string(kHeader) + route, "ok.yaml", "scenes/scenarios");
  EXPECT_FALSE(none.perturbations.any());
  EXPECT_EQ(none.perturbations.seed, 3u);
  const Scenario s = parseScenario(std::string(kHeader) + route + R"(perturbations:
  camera_mount:
    left: {roll_deg: 0.5, pitch_deg: -1, yaw_deg: 2, x: 0.01, z: -0.02, drift_deg_min: {yaw: 0.1}}
  dropouts: {rate: 0.05, burst_frames: 3, kinds: [frozen, black], cameras: [front, rear]}
  exposure_steps: {period_s: 4, stops: 0.5}
  can: {time_offset_s: -0.03, jitter_s: 0.002}
  wheel_slip: [{from_s: 2, to_s: 3.5, slip: 0.15}]
)", "ok.yaml", "scenes/scenarios");
  const Perturbations& p = s.perturbations;
  EXPECT_EQ(p.seed, 3u);
  EXPECT_FALSE(p.own_seed);
  ASSERT_EQ(p.camera_mount.size(), 1u);
  EXPECT_EQ(p.camera_mount[0].camera, "left");
  EXPECT_EQ(p.camera_mount[0].rotation_deg, Eigen::Vector3d(0.5, -1, 2));
  EXPECT_EQ(p.camera_mount[0].translation_m, Eigen::Vector3d(0.01, 0, -0.02));
  EXPECT_EQ(p.camera_mount[0].drift_deg_per_min, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_EQ(p.dropouts.rate, 0.05);
  EXPECT_EQ(p.dropouts.burst_frames, 3);
  EXPECT_EQ(p.dropouts.kinds, (std::vector<CameraFault>{CameraFault::kFrozen, CameraFault::kBlack}));
  EXPECT_EQ(p.dropouts.cameras, (std::vector<std::string>{"front", "rear"}));
  EXPECT_EQ(p.exposure_steps.period_s, 4.0);
  EXPECT_EQ(p.can.time_offset_s, -0.03);
  ASSERT_EQ(p.wheel_slip.size(), 1u);
  EXPECT_EQ(p.wheel_slip[0].slip, 0.15);
  EXPECT_NE(p.summary().find("dropouts: 5 % of frames in bursts of 3, frozen, black, cameras front, rear"),
            std::string::npos)
      << p.summary();
  const Scenario own = parseScenario(std::string(kHeader) + route + "perturbations: {seed: 77}\n", "ok.yaml", "scenes/scenarios");
  EXPECT_EQ(own.perturbations.seed, 77u);
  EXPECT_TRUE(own.perturbations.own_seed);
}

// A sweep's point: one field set, maps made on the way, list items by index, every check run
// again; a path that does not fit the document is an error naming --sweep.
TEST(Scenario, WithScenarioFieldSetsOneFieldAndChecksItAgain) {
  const Scenario base = parseScenario(std::string(kHeader) + "path:\n  - straight: 5\n  - arc: {radius: 6, angle_deg: 90}\n",
                                      "ok.yaml", "scenes/scenarios");
  const Scenario a = withScenarioField(base, "perturbations.camera_mount.front.yaw_deg", 1.5);
  ASSERT_EQ(a.perturbations.camera_mount.size(), 1u);
  EXPECT_EQ(a.perturbations.camera_mount[0].rotation_deg.z(), 1.5);
  EXPECT_EQ(a.manoeuvres.size(), base.manoeuvres.size());
  const Scenario b = withScenarioField(base, "path[1].arc.radius", 8);
  EXPECT_NEAR(b.manoeuvres[1].length, 8 * M_PI / 2, 1e-12);
  EXPECT_EQ(withScenarioField(base, "seed", 12).seed, 12u);
  EXPECT_EQ(withScenarioField(base, "seed", 12).perturbations.seed, 12u);
  const auto field = [&](const std::string& f, double v) {
    try {
      withScenarioField(base, f, v);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field("path[7].arc.radius", 1), "--sweep");
  EXPECT_EQ(field("speed.max.fast", 1), "--sweep");
  EXPECT_EQ(field("path[x].arc", 1), "--sweep");
  EXPECT_EQ(field("perturbations.dropouts.rate", 2), "perturbations.dropouts.rate");
  EXPECT_EQ(field("path[1].arc.radius", 1), "path[1].arc.radius");
}

// segmentation_noise: a preset, fields beside it override it; no block is the fitted preset;
// an unknown preset and out-of-range fields are errors that name the field.
TEST(Scenario, SegmentationNoisePresets) {
  const std::string path = "path:\n  - straight: 5\n";
  const Scenario none = parseScenario(std::string(kHeader) + path, "ok.yaml", "scenes/scenarios");
  const SegmentationNoise fitted = SegmentationNoise::fromPreset("fitted");
  EXPECT_FALSE(none.segmentation_noise.given);
  EXPECT_EQ(none.segmentation_noise.preset, "fitted");
  EXPECT_EQ(none.segmentation_noise.boundary_displacement_px, fitted.boundary_displacement_px);
  EXPECT_GT(fitted.boundary_range_exponent, 0.0);

  const Scenario harsh = parseScenario(std::string(kHeader) + "segmentation_noise: {preset: harsh, flicker: 0.25}\n" + path,
                                       "ok.yaml", "scenes/scenarios");
  EXPECT_TRUE(harsh.segmentation_noise.given);
  EXPECT_EQ(harsh.segmentation_noise.boundary_displacement_px, 3.0);
  EXPECT_EQ(harsh.segmentation_noise.boundary_correlation_px, 40.0);
  EXPECT_EQ(harsh.segmentation_noise.boundary_range_exponent, 0.0);
  EXPECT_EQ(harsh.segmentation_noise.flicker, 0.25);  // overridden

  // Without a preset the fields not given are 0 (and the period its default).
  const Scenario own = parseScenario(std::string(kHeader) + "segmentation_noise: {boundary_displacement_px: 2}\n" + path,
                                     "ok.yaml", "scenes/scenarios");
  EXPECT_EQ(own.segmentation_noise.boundary_displacement_px, 2.0);
  EXPECT_EQ(own.segmentation_noise.false_obstacle_blobs, 0.0);
  EXPECT_EQ(own.segmentation_noise.boundary_period_frames, 25);

  const struct {
    const char* block;
    const char* field;
  } bad[] = {{"{preset: gentle}", "segmentation_noise.preset"},
             {"{boundary_static_share: 1.5}", "segmentation_noise.boundary_static_share"},
             {"{boundary_erosion_limit: -0.1}", "segmentation_noise.boundary_erosion_limit"},
             {"{boundary_range_exponent: 9}", "segmentation_noise.boundary_range_exponent"},
             {"{boundary_period_frames: 2.5}", "segmentation_noise.boundary_period_frames"},
             {"{boundary_displacement_px: 1e6}", "segmentation_noise.boundary_displacement_px"},
             {"harsh", "segmentation_noise"}};
  for (const auto& b : bad) {
    SCOPED_TRACE(b.block);
    try {
      parseScenario(std::string(kHeader) + "segmentation_noise: " + b.block + "\n" + path, "bad.yaml",
                    "scenes/scenarios");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), b.field) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(Scenario, WaypointsBecomeStraightsAndFillets) {
  const Scenario s = parseScenario(std::string(kHeader) + R"(waypoints:
  turn_radius: 6
  points: [[0, 0], [20, 0], [20, 20]]
)", "ok.yaml", "scenes/scenarios");
  const AckermannTrajectory t = buildTrajectory(s);
  EXPECT_NEAR(t.length(), 14 + 6 * M_PI / 2 + 14, 1e-9);
  const SE2 end = t.state(t.duration()).pose;
  EXPECT_NEAR(end.x(), 20, 0.02);
  EXPECT_NEAR(end.y(), 20, 0.02);
  EXPECT_NEAR(end.theta(), M_PI / 2, 1e-9);
}

TEST(Scenario, BadInputNamesFileLineAndField) {
  {
    const InputError e = errorOf(std::string(kHeader) + "path:\n  - straight: 5\nbogus: 1\n");
    EXPECT_EQ(e.file(), "bad.yaml:7");
    EXPECT_EQ(e.field(), "bogus");
  }
  {
    const InputError e = errorOf(std::string(kHeader) + "path:\n  - straight: {length: 5, max_speed: -1}\n");
    EXPECT_EQ(e.file(), "bad.yaml:6");
    EXPECT_EQ(e.field(), "path[0].straight.max_speed");
  }
  {
    const InputError e = errorOf(std::string(kHeader) + "path:\n  - straight: 5\n  - arc: {steering_deg: 40, length: 3}\n");
    EXPECT_EQ(e.file(), "bad.yaml:7");
    EXPECT_EQ(e.field(), "path[1].arc.steering_deg");
  }
  {
    const InputError e = errorOf(std::string(kHeader) + "path:\n  - arc: {radius: 3, angle_deg: 90}\n");
    EXPECT_EQ(e.field(), "path[0].arc.radius");  // below the 4.07 m turning radius
  }
  {
    const InputError e = errorOf("scene: ../outdoor-lot.glb\nrig: ../rigs/default-640x400.yaml\nspeed: {max: -1}\npath:\n  - straight: 5\n");
    EXPECT_EQ(e.file(), "bad.yaml:3");
    EXPECT_EQ(e.field(), "speed.max");
  }
  {
    const InputError e = errorOf("scene: ../missing.glb\nrig: ../rigs/default-640x400.yaml\nspeed: {max: 1}\npath:\n  - straight: 5\n");
    EXPECT_EQ(e.file(), "bad.yaml:1");
    EXPECT_EQ(e.field(), "scene");
  }
  {
    const InputError e = errorOf("scene: ../outdoor-lot.glb\nrig: nope.yaml\nspeed: {max: 1}\npath:\n  - straight: 5\n");
    EXPECT_EQ(e.file(), "bad.yaml:2");
    EXPECT_EQ(e.field(), "rig");
  }
  {
    // Infeasible: 0.9 m/s mean with a 1 m/s max on a 10 m straight.
    const InputError e = errorOf("scene: ../outdoor-lot.glb\nrig: ../rigs/default-640x400.yaml\nspeed: {max: 1, mean: 0.9}\npath:\n  - straight: 10\n");
    EXPECT_EQ(e.file(), "bad.yaml:3");
    EXPECT_EQ(e.field(), "speed.mean");
  }
  {
    const InputError e = errorOf(std::string(kHeader) + "path:\n  - fly: 5\n");
    EXPECT_EQ(e.field(), "path[0]");
  }
}

TEST(Scenario, PathThroughAnObstacleNamesTimeAndObject) {
  // Aisle A heading north runs into the parked cars and the island.
  const Scenario s = parseScenario(std::string(kHeader) + "start: {x: -20, y: 0, yaw_deg: 90}\npath:\n  - straight: 12\n",
                                   "bad.yaml", "scenes/scenarios");
  const AckermannTrajectory t = buildTrajectory(s);
  try {
    checkTrajectoryCollisions(t, ObstacleMap(loadGltfScene(s.scene_path)), s.rig.vehicle, s.file);
    FAIL() << "no collision reported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "path[0].straight");
    EXPECT_NE(e.found().find("at t = "), std::string::npos) << e.what();
    EXPECT_NE(e.found().find("hits 'rowA_n_car"), std::string::npos) << e.what();
  }
}

// A scenario's name becomes a folder of the results tree: one that climbs out of it is refused.
TEST(ScenarioTest, ANameThatIsNotAFileNameIsRefused) {
  for (const char* name : {"..", "../../x", "a/b", ".hidden"}) {
    const InputError e = errorOf("name: '" + std::string(name) + "'\n" + kHeader + "path:\n  - straight: 5\n");
    EXPECT_EQ(e.field(), "name") << name;
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parseScenario(std::string("name: lot-2\n") + kHeader + "path:\n  - straight: 5\n", "ok.yaml",
                          "scenes/scenarios").name, "lot-2");
}

// What sizes memory or loops has a limit, with the field named, instead of an allocation failure.
TEST(ScenarioTest, SizesBeyondTheLimitsAreRefusedWithTheField) {
  EXPECT_EQ(errorOf(std::string(kHeader) + "rates: {camera_hz: 1e9}\npath:\n  - straight: 5\n").field(), "rates.camera_hz");
  EXPECT_EQ(errorOf(std::string(kHeader) + "rates: {camera_hz: 1e300}\npath:\n  - straight: 5\n").field(), "rates.camera_hz");
  EXPECT_EQ(errorOf(std::string(kHeader) + "rates: {can_hz: 0.001}\npath:\n  - straight: 5\n").field(), "rates.can_hz");
  EXPECT_EQ(errorOf(std::string(kHeader) + "path:\n  - straight: 1e9\n").field(), "path[0].straight.length");
  EXPECT_EQ(errorOf(std::string(kHeader) + "path:\n  - straight: 5\n  - stop: 1e12\n").field(), "path[1].stop.duration");
  EXPECT_EQ(errorOf(std::string(kHeader) + "path:\n  - arc: {radius: 1e6, angle_deg: 90}\n").field(), "path[0].arc.angle_deg");
}

}  // namespace
}  // namespace vilivo::sim
