// Renders the test parking lot once and writes the images: a quick look for developers.
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>

#include "sim/render/renderer.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se3.h"

int main(int argc, char** argv) {
  const std::string rig_path = argc > 1 ? argv[1] : "scenes/rigs/default-640x400.yaml";
  const std::string out = argc > 2 ? argv[2] : "/tmp";
  const vilivo::Rig rig = vilivo::loadRig(rig_path);
  const vilivo::sim::Scene scene = vilivo::sim::test_scenes::parkingLot();
  vilivo::sim::RenderOptions opt;
  opt.sensor.exposure = 1.6f;
  vilivo::sim::Renderer renderer(scene, rig, opt);
  Eigen::Isometry3d T_W_B = vilivo::makeIsometry(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())), {-3.0, 0.0, 0.0});
  const auto t0 = std::chrono::steady_clock::now();
  const auto frame = renderer.render(T_W_B, 0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu triangles, BVH %.1f ms, frame %.1f ms\n", scene.triangleCount(),
              renderer.bvhBuildMilliseconds(), ms);
  for (const auto& c : frame.cameras) {
    cv::imwrite(out + "/" + c.camera + ".png", c.rgb);
    cv::Mat vis;
    c.label.convertTo(vis, CV_8U, 25);
    cv::imwrite(out + "/" + c.camera + "_label.png", vis);
  }
  cv::imwrite(out + "/free_space.png", frame.free_space);
  return 0;
}
