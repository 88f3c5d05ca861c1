#include "sim/preview/scene_preview.h"

#include "sim/scene/actor_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "sim/trajectory/collision.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

// Linear RGB to 8-bit sRGB, as BGR.
cv::Scalar toBgr(const Eigen::Vector3f& linear) {
  auto enc = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return std::round(255.0f * s);
  };
  return cv::Scalar(enc(linear.z()), enc(linear.y()), enc(linear.x()));
}

// A material's colour seen from afar: its factor times the mean of its texture (texels are sRGB).
Eigen::Vector3f meanColour(const Scene& scene, int material) {
  if (material < 0 || material >= static_cast<int>(scene.materials.size())) return Eigen::Vector3f::Constant(0.8f);
  const Material& m = scene.materials[material];
  Eigen::Vector3f c = m.base_colour;
  if (m.base_colour_texture >= 0 && m.base_colour_texture < static_cast<int>(scene.textures.size())) {
    const TextureImage& t = scene.textures[m.base_colour_texture];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const size_t n = static_cast<size_t>(t.width) * t.height;
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const double s = t.pixels[i * t.channels + k] / 255.0;
        sum[k] += s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
      }
    if (n > 0) c = c.cwiseProduct((sum / static_cast<double>(n)).cast<float>());
  }
  return c;
}

}  // namespace

cv::Mat renderScenePreview(const Scene& scene, const Scenario& scenario, const AckermannTrajectory& trajectory,
                           const PreviewOptions& options) {
  if (!(options.metres_per_pixel > 0) || !(options.footprint_every_m > 0) || options.margin_m < 0)
    throw InputError(scenario.file, "preview", "a positive scale and footprint interval");
  // The drivable ground's extent.
  const GroundBounds ground = groundBounds(scene, scenario.scene_path);
  checkTrajectoryOnGround(trajectory, ground, scenario.file);
  const Eigen::Vector2f lo = ground.lo.cast<float>(), hi = ground.hi.cast<float>();
  const VehicleParams& v = scenario.rig.vehicle;
  const std::vector<VehicleState> samples = trajectory.samplesAlongPath(0.05);
  const Eigen::Vector2d corners_B[4] = {{-v.rear_overhang, -0.5 * v.width}, {v.length - v.rear_overhang, -0.5 * v.width},
                                        {v.length - v.rear_overhang, 0.5 * v.width}, {-v.rear_overhang, 0.5 * v.width}};

  const double mpp = options.metres_per_pixel, margin = options.margin_m;
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / mpp));
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / mpp));
  if (width > 20000 || height > 20000)
    throw InputError(scenario.file, "preview", "an image under 20000 px a side (choose a coarser scale)",
                     std::to_string(width) + "x" + std::to_string(height));
  const double x0 = lo.x() - margin, y1 = hi.y() + margin;
  auto px = [&](double x, double y) { return cv::Point2d((x - x0) / mpp, (y1 - y) / mpp); };
  // Sub-pixel drawing: 4 fractional bits.
  constexpr int kShift = 4;
  auto fix = [&](const cv::Point2d& p) { return cv::Point(cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift))); };

  cv::Mat img(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  // Triangles from the lowest to the highest, so that what stands on the ground covers it.
  struct Tri {
    float z;
    int mesh;
    uint32_t first;
  };
  std::vector<Tri> tris;
  for (size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& m = scene.meshes[mi];
    if (m.semantic_class == SemanticClass::kCeiling || m.semantic_class == SemanticClass::kSky) continue;
    if (m.name.rfind("actor/", 0) == 0) continue;  // a moving actor's: drawn with its path below
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const float z = std::max({m.positions[m.indices[i]].z(), m.positions[m.indices[i + 1]].z(),
                                m.positions[m.indices[i + 2]].z()});
      tris.push_back({z, static_cast<int>(mi), static_cast<uint32_t>(i)});
    }
  }
  std::stable_sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) { return a.z < b.z; });
  std::vector<cv::Scalar> colours;
  for (const Mesh& m : scene.meshes) colours.push_back(toBgr(meanColour(scene, m.material)));
  for (const Tri& t : tris) {
    const Mesh& m = scene.meshes[t.mesh];
    cv::Point pts[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = m.positions[m.indices[t.first + k]];
      pts[k] = fix(px(p.x(), p.y()));
    }
    cv::fillConvexPoly(img, pts, 3, colours[t.mesh], cv::LINE_AA, kShift);
  }

  // Footprints at intervals, then the path on top.
  double next = 0.0;
  for (const VehicleState& s : samples) {
    if (s.distance + 1e-9 < next && &s != &samples.back()) continue;
    next = s.distance + options.footprint_every_m;
    cv::Point pts[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d c = s.pose * corners_B[k];
      pts[k] = fix(px(c.x(), c.y()));
    }
    cv::polylines(img, std::vector<std::vector<cv::Point>>{{pts, pts + 4}}, true, cv::Scalar(0, 200, 255), 1,
                  cv::LINE_AA, kShift);
  }
  for (size_t i = 1; i < samples.size(); ++i) {
    const bool reverse = samples[i].speed < 0 || samples[i - 1].speed < 0;
    cv::line(img, fix(px(samples[i - 1].pose.x(), samples[i - 1].pose.y())),
             fix(px(samples[i].pose.x(), samples[i].pose.y())),
             reverse ? cv::Scalar(255, 120, 0) : cv::Scalar(0, 0, 230), 2, cv::LINE_AA, kShift);
  }
  // The actors: each one's path (vehicles magenta, pedestrians cyan), its footprint where it
  // starts and its name.
  for (size_t i = 0; i < scenario.actors.size(); ++i) {
    const ActorSpec& spec = scenario.actors[i];
    const ActorMotion motion(spec);
    const bool vehicle = spec.kind == ActorSpec::Kind::kVehicle;
    const cv::Scalar colour = vehicle ? cv::Scalar(230, 0, 230) : cv::Scalar(230, 230, 0);
    std::vector<cv::Point> line;
    for (double t = spec.start_time_s; t <= motion.endTime() + 0.1; t += 0.1) {
      const SE2 g = motion.groundPose(t);
      line.push_back(fix(px(g.x(), g.y())));
    }
    cv::polylines(img, std::vector<std::vector<cv::Point>>{line}, false, colour, 2, cv::LINE_AA, kShift);
    Eigen::Vector2f flo, fhi;
    modelFootprint(actorModel(spec, i), &flo, &fhi);
    const SE2 g0 = motion.groundPose(0.0);
    const Eigen::Vector2d fc[4] = {{flo.x(), flo.y()}, {fhi.x(), flo.y()}, {fhi.x(), fhi.y()}, {flo.x(), fhi.y()}};
    cv::Point pts[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d c = g0 * fc[k];
      pts[k] = fix(px(c.x(), c.y()));
    }
    cv::fillConvexPoly(img, pts, 4, colour * 0.6, cv::LINE_AA, kShift);
    cv::polylines(img, std::vector<std::vector<cv::Point>>{{pts, pts + 4}}, true, colour, 1, cv::LINE_AA, kShift);
    cv::putText(img, spec.name, px(g0.x(), g0.y()) + cv::Point2d(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1,
                cv::LINE_AA);
  }
  const VehicleState& a = samples.front();
  const VehicleState& b = samples.back();
  const cv::Point2d start = px(a.pose.x(), a.pose.y());
  const cv::Point2d ahead = px(a.pose.x() + 2.0 * std::cos(a.pose.theta()), a.pose.y() + 2.0 * std::sin(a.pose.theta()));
  cv::circle(img, fix(start), 6 << kShift, cv::Scalar(0, 200, 0), 2, cv::LINE_AA, kShift);
  cv::arrowedLine(img, fix(start), fix(ahead), cv::Scalar(0, 200, 0), 2, cv::LINE_AA, kShift, 0.3);
  cv::drawMarker(img, px(b.pose.x(), b.pose.y()), cv::Scalar(255, 255, 255), cv::MARKER_TILTED_CROSS, 14, 2);
  // A 5 m scale bar and the scenario's name.
  const cv::Point bar0(20, height - 20), bar1(20 + static_cast<int>(std::round(5.0 / mpp)), height - 20);
  cv::line(img, bar0, bar1, cv::Scalar(255, 255, 255), 3);
  cv::putText(img, "5 m", bar0 + cv::Point(0, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  char title[200];
  std::snprintf(title, sizeof title, "%s: %.1f m, %.1f s", scenario.name.c_str(), trajectory.length(), trajectory.duration());
  cv::putText(img, title, cv::Point(20, 30), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  return img;
}

}  // namespace vilivo::sim
