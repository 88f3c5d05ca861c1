// Moving actors through the renderer and the dataset (issue 25): an actor is seen in the labels
// at the pixels its position projects to and leaves them when it walks away, the exact free
// space follows it, the actors' frames are the same bytes on one thread and on two and in any
// order, and a scenario whose actor meets the ego vehicle is refused at authoring time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "sim/dataset/dataset_writer.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/render/frame_renderer.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"

namespace vilivo::sim {
namespace {

namespace fs = std::filesystem;

// The ego drives 3 m east along the lot's aisle A; a pedestrian stands 8 m ahead of it until
// t = 1 s, then walks north out of the aisle at 2 m/s.
Scenario lotWithPedestrian(const std::string& more = "") {
  const std::string root = fs::current_path().string();
  return parseScenario("scene: " + root + "/scenes/outdoor-lot.glb\nrig: " + root +
                           "/scenes/rigs/default-640x400.yaml\nseed: 5\nrates: {camera_hz: 10, can_hz: 30}\n"
                           "limits: {accel: 0.8, decel: 0.8, lateral_accel: 1}\nspeed: {max: 0.8}\n"
                           "start: {x: -20, y: -1.5, yaw_deg: 0}\npath:\n  - straight: 3\n"
                           "actors:\n  - {name: p, kind: pedestrian, start_time_s: 1, points: [[-12, -1.5], [-12, 6]], "
                           "walking_speed: 2}\n" +
                           more,
                       "lot.yaml", "");
}

// The label and free-space values where the pedestrian's chest stood before it walked off, at
// frame f (-1: outside the image).
struct Seen {
  int label = -1;
  int free_space = -1;
};
Seen atPedestrian(const RenderedSequence& seq, size_t f) {
  const SequenceFrame frame = seq.frame(f);
  const Eigen::Isometry3d T_W_B = seq.groundTruth()[f].T_W_B;
  const Eigen::Vector3d chest_W(-12, -1.5, 1.2);
  const RigCamera& front = seq.rig().cameras[0];
  EXPECT_EQ(front.name, "front");
  Eigen::Vector2d px;
  Seen s;
  // Within the lens and within the image (the fisheye circle is cropped at the top and bottom).
  if (front.model->project((T_W_B * front.T_B_C).inverse() * chest_W, &px)) {
    const cv::Point p(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
    if (cv::Rect(0, 0, frame.label[0].cols, frame.label[0].rows).contains(p)) s.label = frame.label[0].at<uint8_t>(p);
  }
  const BevGrid grid(seq.rig().vehicle.footprintCentre());
  const Eigen::Vector2d p_B = (T_W_B.inverse() * Eigen::Vector3d(-12, -1.5, 0)).head<2>();
  const Eigen::Vector2d uv = grid.baseToPixel(p_B);
  const cv::Point q(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  EXPECT_TRUE(cv::Rect(0, 0, frame.free_space.cols, frame.free_space.rows).contains(q));
  if (cv::Rect(0, 0, frame.free_space.cols, frame.free_space.rows).contains(q)) s.free_space = frame.free_space.at<uint8_t>(q);
  return s;
}

TEST(Actors, APedestrianIsInTheLabelsAndTheFreeSpaceWhereItStandsAndLeavesThem) {
  const RenderedSequence seq(lotWithPedestrian(), 320, 200);
  const Seen before = atPedestrian(seq, 0);
  EXPECT_EQ(before.label, static_cast<int>(SemanticClass::kPedestrian));  // in the image, on it
  EXPECT_EQ(before.free_space, kBevOccupied);
  // At t = 2 s it has walked 2 m north: the spot, still in view, shows something else.
  const Seen after = atPedestrian(seq, 20);
  EXPECT_GE(after.label, 0) << "the spot is in the image";
  EXPECT_NE(after.label, static_cast<int>(SemanticClass::kPedestrian));
  EXPECT_EQ(after.free_space, kBevFree);
  // Back to frame 0 after frame 20: the scene is posed for the frame asked, whatever came before.
  const Seen again = atPedestrian(seq, 0);
  EXPECT_EQ(again.label, before.label);
  const SequenceFrame a = seq.frame(5), b = RenderedSequence(lotWithPedestrian(), 320, 200).frame(5);
  for (size_t c = 0; c < a.rgb.size(); ++c) EXPECT_EQ(cv::norm(a.rgb[c], b.rgb[c], cv::NORM_INF), 0.0) << c;
}

TEST(Actors, ActorFramesAreTheSameBytesOnAnyThreadCountAndSplit) {
  const Scenario s = lotWithPedestrian(
      "  - {name: c, kind: vehicle, start: {x: 0, y: 1.75, yaw_deg: 180}, speed: {max: 2}, path: [{straight: 12}]}\n");
  const fs::path base = fs::path(::testing::TempDir()) / ("actors_threads_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::map<std::string, std::string> trees[3];
  for (int k = 0; k < 3; ++k) {
    WriterOptions wo;
    wo.width = 160;
    wo.height = 100;
    wo.threads = k == 0 ? 1 : 2;
    const fs::path dir = base / std::to_string(k);
    if (k == 2) {  // two halves, the second first
      wo.first_frame = 20;
      writeDataset(s, dir.string(), wo);
      wo.first_frame = 0;
      wo.end_frame = 20;
    }
    ASSERT_TRUE(writeDataset(s, dir.string(), wo).complete);
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) trees[k][fs::relative(e.path(), dir).string()] = readFile(e.path().string());
  }
  EXPECT_GT(trees[0].size(), 100u);
  EXPECT_TRUE(trees[0] == trees[1]);
  EXPECT_TRUE(trees[0] == trees[2]);
  fs::remove_all(base);
}

TEST(Actors, AnActorInTheEgoPathIsRefusedNamingIt) {
  // The pedestrian waits on the ego's path until t = 30 s: the ego reaches it first.
  const std::string root = fs::current_path().string();
  const Scenario s = parseScenario(
      "scene: " + root + "/scenes/outdoor-lot.glb\nrig: " + root +
          "/scenes/rigs/default-640x400.yaml\nspeed: {max: 0.8}\nlimits: {lateral_accel: 1}\n"
          "start: {x: -20, y: -1.5, yaw_deg: 0}\npath:\n  - straight: 10\n"
          "actors:\n  - {name: p, kind: pedestrian, start_time_s: 30, points: [[-14, -1.5], [-14, 6]]}\n",
      "lot.yaml", "");
  try {
    RenderedSequence seq(s, 160, 100);
    FAIL() << "the ego drives into the pedestrian";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "actors[0]");
    EXPECT_NE(e.found().find("'p' meets it"), std::string::npos) << e.what();
  }
  // The osmesa backend draws static scenes only, and says so.
  EXPECT_THROW(RenderedSequence(lotWithPedestrian(), 160, 100, RendererBackend::kOsMesa), InputError);
}

}  // namespace
}  // namespace vilivo::sim
