#include "sim/preview/scene_preview.h"

#include <gtest/gtest.h>

#include "sim/scene/gltf_loader.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {
namespace {

struct Demo {
  Scenario scenario = loadScenario("scenes/scenarios/demo-garage.yaml");
  Scene scene = loadGltfScene(scenario.scene_path);
  AckermannTrajectory trajectory = buildTrajectory(scenario);
};

Demo& demo() {
  static Demo d;
  return d;
}

// The pixel of a ground point, as the preview maps it (its ground extent plus the margin).
cv::Point pixelOf(const Scene& scene, const PreviewOptions& o, double x, double y) {
  Eigen::Vector2f lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Mesh& m : scene.meshes)
    if (isFreeSpace(m.semantic_class))
      for (const auto& p : m.positions) {
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
      }
  return cv::Point(static_cast<int>((x - (lo.x() - o.margin_m)) / o.metres_per_pixel),
                   static_cast<int>(((hi.y() + o.margin_m) - y) / o.metres_per_pixel));
}

TEST(ScenePreview, DrawsThePathWhereTheTrajectoryGoes) {
  Demo& d = demo();
  PreviewOptions o;
  const cv::Mat img = renderScenePreview(d.scene, d.scenario, d.trajectory, o);
  ASSERT_EQ(img.type(), CV_8UC3);
  // Forward driving is drawn red (BGR 0, 0, 230) along the path: look near its points.
  int red_found = 0, checked = 0;
  for (double t = 5.0; t < d.trajectory.duration() - 2.0; t += 2.0) {  // past the start arrow
    const SE2 p = d.trajectory.state(t).pose;
    const cv::Point c = pixelOf(d.scene, o, p.x(), p.y());
    ++checked;
    bool red = false;
    for (int dy = -2; dy <= 2 && !red; ++dy)
      for (int dx = -2; dx <= 2 && !red; ++dx) {
        const cv::Vec3b v = img.at<cv::Vec3b>(c.y + dy, c.x + dx);
        red = v[2] > 150 && v[1] < 80 && v[0] < 80;
      }
    red_found += red;
  }
  EXPECT_GT(checked, 5);
  EXPECT_EQ(red_found, checked);
  // A point of the garage 8 m beside the path is not red.
  const SE2 mid = d.trajectory.state(0.5 * d.trajectory.duration()).pose;
  const cv::Vec3b off = img.at<cv::Vec3b>(pixelOf(d.scene, o, mid.x(), mid.y() - 8.0));
  EXPECT_FALSE(off[2] > 150 && off[1] < 80 && off[0] < 80);
  // Greener than anything else at the start.
  const SE2 s = d.trajectory.state(0.0).pose;
  const cv::Point sc = pixelOf(d.scene, o, s.x(), s.y());
  int green = 0;
  for (int dy = -8; dy <= 8; ++dy)
    for (int dx = -8; dx <= 8; ++dx) {
      const cv::Vec3b v = img.at<cv::Vec3b>(sc.y + dy, sc.x + dx);
      green += v[1] > 150 && v[0] < 80 && v[2] < 80;
    }
  EXPECT_GT(green, 10);
}

TEST(ScenePreview, APathLeavingTheSceneIsAnErrorNamingTheScenario) {
  Demo& d = demo();
  std::string text = d.scenario.text;
  const size_t at = text.find("  points:");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "  points: [[13, 0], [24.5, 0], [24.5, 120]]\n";
  const Scenario far = parseScenario(text, "far.yaml", "scenes/scenarios");
  try {
    renderScenePreview(d.scene, far, buildTrajectory(far));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("far.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("path"), std::string::npos) << m;
    EXPECT_NE(m.find("leaves"), std::string::npos) << m;
  }
}

TEST(ScenePreview, ImpossibleOptionsAreAnError) {
  Demo& d = demo();
  PreviewOptions o;
  o.metres_per_pixel = 0.0;
  EXPECT_THROW(renderScenePreview(d.scene, d.scenario, d.trajectory, o), InputError);
  o.metres_per_pixel = 1e-4;  // far too many pixels
  EXPECT_THROW(renderScenePreview(d.scene, d.scenario, d.trajectory, o), InputError);
}

}  // namespace
}  // namespace vilivo::sim
