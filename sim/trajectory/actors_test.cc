// Tests of the moving actors: a pedestrian's pose and bob in closed form, a vehicle that waits for
// its start time and then drives its own path, the models' footprints, posing in a scene, the
// authoring checks, and the actors block's errors.
#include "sim/trajectory/actors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene/actor_models.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

ActorSpec walker() {
  ActorSpec a;
  a.name = "w";
  a.kind = ActorSpec::Kind::kPedestrian;
  a.model = "pedestrian";
  a.semantic_class = SemanticClass::kPedestrian;
  a.start_time_s = 2.0;
  a.points = {{0, 0}, {4, 0}, {4, 3}};
  a.walking_speed = 1.0;
  a.gait_bob_m = 0.04;
  a.field = "actors[0]";
  return a;
}

TEST(ActorMotion, APedestrianWalksItsPolylineAndBobs) {
  const ActorMotion m(walker());
  EXPECT_DOUBLE_EQ(m.endTime(), 2.0 + 7.0);
  // Waiting at the start, then 1 m/s along the first leg, then up the second.
  EXPECT_TRUE(m.groundPose(1.0).translation().isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_NEAR((m.groundPose(3.5).translation() - Eigen::Vector2d(1.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.groundPose(3.5).theta(), 0.0, 1e-12);
  EXPECT_NEAR((m.groundPose(7.0).translation() - Eigen::Vector2d(4, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.groundPose(7.0).theta(), M_PI / 2, 1e-12);
  EXPECT_TRUE(m.groundPose(20.0).translation().isApprox(Eigen::Vector2d(4, 3)));
  // The bob: up to gait_bob_m while walking, twice a stride; none standing.
  double top = 0.0;
  for (double t = 2.0; t < 9.0; t += 0.01) top = std::max(top, m.pose(t).translation().z());
  EXPECT_NEAR(top, 0.04, 1e-4);
  EXPECT_NEAR(m.pose(2.0 + 0.35).translation().z(), 0.04, 1e-9);  // a quarter stride (1.4 m)
  EXPECT_EQ(m.pose(1.0).translation().z(), 0.0);
  EXPECT_EQ(m.pose(30.0).translation().z(), 0.0);
}

TEST(ActorMotion, AVehicleWaitsThenDrivesItsPath) {
  ActorSpec a;
  a.name = "car";
  a.field = "actors[0]";
  a.start = SE2(10, 2, M_PI);
  a.start_time_s = 5.0;
  a.speed.max_speed = 2.0;
  a.limits.lateral_accel = 1.0;
  a.vehicle.wheelbase = 2.7;
  a.vehicle.max_steering_angle_deg = 35;
  Manoeuvre m;
  m.length = 20;
  m.field = "actors[0].path[0].straight";
  a.manoeuvres = {m};
  const ActorMotion motion(a);
  ASSERT_NE(motion.path(), nullptr);
  EXPECT_TRUE(motion.groundPose(4.9).translation().isApprox(Eigen::Vector2d(10, 2)));
  EXPECT_LT(motion.groundPose(10.0).x(), 10.0);  // westwards
  EXPECT_NEAR(motion.groundPose(100.0).x(), -10.0, 1e-9);
  EXPECT_NEAR(motion.endTime(), 5.0 + motion.path()->duration(), 1e-12);
  // An infeasible profile names the actor.
  a.speed.max_speed = 50.0;
  try {
    ActorMotion bad(a);
    FAIL() << "50 m/s in 20 m";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "actors[0].speed.max");
  }
}

TEST(SceneActors, ModelsArePosedInTheSceneAndChecksFindOverlaps) {
  Scene scene;
  ActorSpec car;
  car.name = "car";
  car.kind = ActorSpec::Kind::kVehicle;
  car.model = "car";
  car.seed = 3;
  car.field = "actors[0]";
  car.start = SE2(0, 5, 0);
  car.speed.max_speed = 1.0;
  car.limits.lateral_accel = 1.0;
  const CarShape shape = randomCarShape(3, 0);
  car.vehicle.wheelbase = shape.wheelbase;
  car.vehicle.max_steering_angle_deg = 35;
  Manoeuvre m;
  m.length = 10;
  m.field = "actors[0].path[0]";
  car.manoeuvres = {m};
  ActorSpec w = walker();
  w.field = "actors[1]";
  const SceneActors actors({car, w}, &scene);
  ASSERT_EQ(actors.motions().size(), 2u);
  EXPECT_EQ(actors.movingMeshes().size(), scene.meshes.size());
  // The car's footprint: its length and width, the origin on the rear axle.
  const auto& [lo, hi] = actors.footprints()[0];
  EXPECT_NEAR(hi.x() - lo.x(), shape.length + 0.08, 0.02);  // bumpers stand 4 cm proud
  EXPECT_NEAR(hi.y() - lo.y(), shape.width, 0.01);
  EXPECT_NEAR(lo.x(), -shape.rear_overhang - 0.04, 0.01);
  // Posed at t: every vertex moved by the actor's pose.
  actors.poseAt(6.0, &scene);
  const Eigen::Isometry3d T = actors.motions()[1].pose(6.0);
  const size_t first_walker_mesh = actors.movingMeshes().size() - proceduralPedestrian(w.seed, 1, "w").meshes.size();
  const Mesh& mesh = scene.meshes[first_walker_mesh];
  const Scene rest = proceduralPedestrian(w.seed, 1, "w");
  EXPECT_TRUE(mesh.positions[0].isApprox((T.cast<float>() * rest.meshes[0].positions[0]), 1e-5f));
  EXPECT_EQ(mesh.semantic_class, SemanticClass::kPedestrian);
  EXPECT_EQ(scene.meshes[0].semantic_class, SemanticClass::kVehicle);
  // The ego driving into the standing walker is refused, naming it.
  VehicleParams ego;
  ego.wheelbase = 2.85;
  ego.length = 4.8;
  ego.width = 1.85;
  ego.rear_overhang = 1.05;
  ego.max_steering_angle_deg = 35;
  MotionLimits lim;
  lim.lateral_accel = 1.0;
  Manoeuvre straight;
  straight.length = 8;
  straight.field = "path[0]";
  const AckermannTrajectory clear(SE2(-10, -3, 0), {straight}, ego, lim, {1.0, 0.0}, "s.yaml");
  EXPECT_NO_THROW(checkActorsClear(actors, clear, ego, "s.yaml"));
  const AckermannTrajectory into(SE2(-6, 0, 0), {straight}, ego, lim, {1.0, 0.0}, "s.yaml");
  try {
    checkActorsClear(actors, into, ego, "s.yaml");
    FAIL() << "the ego drives into the walker waiting at the origin";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "actors[1]");
    EXPECT_NE(e.found().find("'w' meets it at t = "), std::string::npos) << e.what();
  }
}

// The actors block: parsed into specs, and each bad field named.
TEST(Scenario, TheActorsBlockIsReadAndItsErrorsNameTheField) {
  const std::string head = "scene: scenes/outdoor-lot.glb\nrig: scenes/rigs/default-640x400.yaml\nseed: 4\n"
                           "speed: {max: 1}\nlimits: {lateral_accel: 1}\npath:\n  - straight: 5\n";
  const Scenario s = parseScenario(head + R"(actors:
  - {name: a, kind: vehicle, start: {x: 5, y: 3, yaw_deg: 180}, speed: {max: 1.5}, path: [{straight: 10}, {arc: {radius: 6, angle_deg: 45}}]}
  - {name: b, kind: pedestrian, start_time_s: 3, points: [[0, 4], [2, 4]], walking_speed: 1.1, gait_bob_m: 0.02, class: other_obstacle}
)", "s.yaml", "");
  ASSERT_EQ(s.actors.size(), 2u);
  EXPECT_EQ(s.actors[0].kind, ActorSpec::Kind::kVehicle);
  EXPECT_EQ(s.actors[0].model, "car");
  EXPECT_EQ(s.actors[0].manoeuvres.size(), 2u);
  EXPECT_NEAR(s.actors[0].start.theta(), M_PI, 1e-12);
  EXPECT_EQ(s.actors[0].seed, 4u);
  EXPECT_EQ(s.actors[1].semantic_class, SemanticClass::kOtherObstacle);
  EXPECT_EQ(s.actors[1].points.size(), 2u);
  EXPECT_EQ(s.actors[1].start_time_s, 3.0);
  const auto field = [&](const std::string& actor) {
    try {
      parseScenario(head + "actors:\n  - " + actor + "\n", "s.yaml", "");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  const std::string car = "name: a, kind: vehicle, speed: {max: 1}, ";
  EXPECT_EQ(field("{name: a, kind: bus}"), "actors[0].kind");
  EXPECT_EQ(field("{kind: vehicle}"), "actors[0].name");
  EXPECT_EQ(field("{name: a/b, kind: pedestrian, points: [[0, 0], [1, 0]]}"), "actors[0].name");
  EXPECT_EQ(field("{" + car + "path: [{straight: 5}], wings: 2}"), "actors[0].wings");
  EXPECT_EQ(field("{" + car + "path: [{arc: {radius: 2, angle_deg: 90}}]}"), "actors[0].path[0].arc.radius");
  EXPECT_EQ(field("{" + car + "path: [{straight: 5}, {stop: auto}, {straight: 5}]}"), "actors[0].path[1].stop");
  EXPECT_EQ(field("{" + car + "path: [{straight: 0.3}], speed: {max: 9}}"), "actors[0].speed");
  EXPECT_EQ(field("{name: a, kind: vehicle, speed: {max: 5}, path: [{straight: 1}]}"), "actors[0].speed.max");
  EXPECT_EQ(field("{" + car + "path: [{straight: 5}], model: no-such.glb}"), "actors[0].model");
  EXPECT_EQ(field("{" + car + "path: [{straight: 5}], class: sky}"), "actors[0].class");
  EXPECT_EQ(field("{name: a, kind: pedestrian, points: [[0, 0]]}"), "actors[0].points");
  EXPECT_EQ(field("{name: a, kind: pedestrian, points: [[0, 0], [0, 0]]}"), "actors[0].points[1]");
  EXPECT_EQ(field("{name: a, kind: pedestrian, points: [[0, 0], [1, 0]], walking_speed: 9}"), "actors[0].walking_speed");
  EXPECT_EQ(field("{name: a, kind: pedestrian, points: [[0, 0], [1, 0]], start: {x: 1}}"), "actors[0].start");
  try {
    parseScenario(head + "actors:\n  - {name: a, kind: pedestrian, points: [[0, 9], [1, 9]]}\n"
                         "  - {name: a, kind: pedestrian, points: [[0, 9], [1, 9]]}\n",
                  "s.yaml", "");
    FAIL() << "a name twice";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "actors[1].name");
  }
}

}  // namespace
}  // namespace vilivo::sim
