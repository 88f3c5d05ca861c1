#include "sim/render/renderer.h"

#include "sim/render/osmesa_renderer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "vilivo/core/simd.h"
#include "sim/render/frame_renderer.h"
#include "sim/scene/test_scenes.h"
#include "sim/render/texture.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se3.h"

namespace vilivo::sim {
namespace {

using test_scenes::addBox;
using test_scenes::addGround;

const Rig& smallRig() {
  static const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  return rig;
}

RenderOptions noiseless() {
  RenderOptions o;
  o.sensor.noise = false;
  o.sensor.vignetting = 0.0f;
  return o;
}

Eigen::Isometry3d pose(double x, double y, double yaw) {
  return makeIsometry(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), {x, y, 0.0});
}

// The tests that both backends must pass (frame_renderer.h).
class BackendTest : public ::testing::TestWithParam<RendererBackend> {
 protected:
  std::unique_ptr<FrameRenderer> make(const Scene& scene, const Rig& rig, RenderOptions o) const {
    o.backend = GetParam();
    return makeRenderer(scene, rig, o);
  }
};

INSTANTIATE_TEST_SUITE_P(Backends, BackendTest,
                         ::testing::Values(RendererBackend::kEmbree, RendererBackend::kOsMesa),
                         [](const auto& info) { return rendererBackendName(info.param); });

// A small cube at a known point lands where the camera model projects that point: the centroid of
// its label pixels is within 0.5 px of camera.project(), in front of each camera and 92 degrees to
// its side.
TEST_P(BackendTest, MarkerLandsWhereTheCameraModelProjects) {
  const Rig& rig = smallRig();
  const Eigen::Isometry3d T_W_B = pose(1.0, 2.0, 0.3);
  Material glow;
  glow.emissive = Eigen::Vector3f(1, 1, 1);
  for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
    const RigCamera& cam = rig.cameras[ci];
    const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
    // Markers in several directions, far enough apart in the image to tell apart.
    Scene scene;
    scene.materials.push_back(glow);
    std::vector<Eigen::Vector2d> expected;
    for (const double theta_deg : {0.0, 35.0, 70.0, 92.0}) {
      for (const double phi : {0.0, 1.2, 3.4, 5.0}) {
        if (theta_deg == 0.0 && phi != 0.0) continue;
        const double th = theta_deg * M_PI / 180.0;
        const Eigen::Vector3d d_C(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th));
        Eigen::Vector2d px;
        ASSERT_TRUE(cam.model->project(d_C, &px));
        // The 640x400 crop does not see every direction of the 190 degree lens.
        if (px.x() < 8 || px.y() < 8 || px.x() > cam.model->width() - 8 || px.y() > cam.model->height() - 8)
          continue;
        expected.push_back(px);
        // About 5 px across at 3 m.
        const float h = theta_deg > 80.0 ? 0.06f : 0.04f;
        const Eigen::Vector3f p_W = (T_W_C * (3.0 * d_C)).cast<float>();
        addBox(&scene, p_W - Eigen::Vector3f::Constant(h), p_W + Eigen::Vector3f::Constant(h),
               SemanticClass::kOtherObstacle, 0, "marker");
      }
    }
    ASSERT_GE(expected.size(), 8u) << cam.name;
    RenderOptions o = noiseless();
    o.free_space = false;
    const CameraImages img = make(scene, rig, o)->render(T_W_B, 0).cameras[ci];
    for (const Eigen::Vector2d& e : expected) {
      double su = 0, sv = 0;
      int n = 0;
      for (int v = static_cast<int>(e.y()) - 12; v <= static_cast<int>(e.y()) + 12; ++v)
        for (int u = static_cast<int>(e.x()) - 12; u <= static_cast<int>(e.x()) + 12; ++u) {
          if (u < 0 || v < 0 || u >= img.label.cols || v >= img.label.rows) continue;
          if (img.label.at<uint8_t>(v, u) != static_cast<uint8_t>(SemanticClass::kOtherObstacle)) continue;
          su += u;
          sv += v;
          ++n;
        }
      ASSERT_GT(n, 4) << cam.name << " marker at " << e.transpose();
      EXPECT_NEAR(su / n, e.x(), 0.5) << cam.name << " marker at " << e.transpose();
      EXPECT_NEAR(sv / n, e.y(), 0.5) << cam.name << " marker at " << e.transpose();
    }
  }
}

// The label of a ray, for a ground plane and one box, computed directly: the class of the first
// surface along it, except that ground under the box (a body raised off the ground, seen through
// the gap beneath it) is the box's, as nothing may stand on free space below the clearance.
// `under` counts the rays that see such ground.
SemanticClass analyticLabel(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi, double ground_half, bool* under = nullptr) {
  double t_box = std::numeric_limits<double>::infinity();
  double t0 = 0.0, t1 = t_box;
  bool hit = true;
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) hit = false;
  }
  if (hit) t_box = t0;
  double t_ground = std::numeric_limits<double>::infinity();
  bool covered = false;
  if (d.z() < 0) {
    const double t = -o.z() / d.z();
    const Eigen::Vector3d p = o + t * d;
    if (std::abs(p.x()) <= ground_half && std::abs(p.y()) <= ground_half) t_ground = t;
    covered = p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() && lo.z() < 2.0;
  }
  if (std::isinf(t_box) && std::isinf(t_ground)) return SemanticClass::kSky;
  if (t_box < t_ground) return SemanticClass::kVehicle;
  if (under) *under = covered;
  return covered ? SemanticClass::kVehicle : SemanticClass::kDrivableGround;
}

// Every camera's labels, away from class edges, against analyticLabel() for one box on a ground
// plane; returns how many of the compared pixels see the ground under the box.
int expectAnalyticLabels(const FrameRenderer& renderer, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Rig& rig = smallRig();
  const Eigen::Isometry3d T_W_B = pose(0.5, 0.2, 0.1);
  const RenderedFrame frame = renderer.render(T_W_B, 0);
  int seen_under = 0;
  for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
    const RigCamera& cam = rig.cameras[ci];
    const CameraImages& img = frame.cameras[ci];
    const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
    const int W = img.label.cols, H = img.label.rows;
    cv::Mat expected(H, W, CV_8UC1, cv::Scalar(0)), under(H, W, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        Eigen::Vector3d b;
        if (!cam.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
        bool covered = false;
        expected.at<uint8_t>(v, u) = static_cast<uint8_t>(
            analyticLabel(T_W_C.translation(), T_W_C.linear() * b, lo, hi, 30.0, &covered));
        under.at<uint8_t>(v, u) = covered;
      }
    int compared = 0, wrong = 0;
    for (int v = 1; v < H - 1; ++v)
      for (int u = 1; u < W - 1; ++u) {
        const uint8_t e = expected.at<uint8_t>(v, u);
        bool edge = false;  // a pixel next to a change of class (or of cover) is allowed either answer
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du)
            edge |= expected.at<uint8_t>(v + dv, u + du) != e || under.at<uint8_t>(v + dv, u + du) != under.at<uint8_t>(v, u);
        if (edge) continue;
        ++compared;
        seen_under += under.at<uint8_t>(v, u);
        wrong += img.label.at<uint8_t>(v, u) != e;
      }
    EXPECT_GT(compared, W * H / 2) << cam.name;
    EXPECT_EQ(wrong, 0) << cam.name;
  }
  return seen_under;
}

Scene boxOnGround(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Scene scene;
  scene.materials.push_back(Material{});
  addGround(&scene, -30, -30, 30, 30, 0.0f, 4, 1.0f, SemanticClass::kDrivableGround, 0, "ground");
  addBox(&scene, lo.cast<float>(), hi.cast<float>(), SemanticClass::kVehicle, 0, "box");
  return scene;
}

TEST_P(BackendTest, LabelsOfABoxSceneMatchTheAnalyticAnswer) {
  const Eigen::Vector3d lo(7.0, -1.0, 0.0), hi(9.0, 1.5, 1.4);  // ahead of the front camera
  const Scene scene = boxOnGround(lo, hi);
  EXPECT_EQ(expectAnalyticLabels(*make(scene, smallRig(), noiseless()), lo, hi), 0);
}

// A body 0.3 m off the ground (a car's between its wheels): the ground the cameras see under it
// is labelled as the body, so that the labels' free space ends at its outline on the ground as
// the exact free space does, wherever the camera is. Without the rule the compared pixels under
// it (several hundred) would be drivable ground.
TEST_P(BackendTest, GroundUnderARaisedBodyIsTheBodys) {
  const Eigen::Vector3d lo(4.0, -1.0, 0.3), hi(6.5, 1.0, 1.4);  // ahead of the front camera
  const Scene scene = boxOnGround(lo, hi);
  EXPECT_GT(expectAnalyticLabels(*make(scene, smallRig(), noiseless()), lo, hi), 300);
}

// Smooth glass mirrors the sky (Schlick's Fresnel over a dark diffuse colour): a wall of it ahead
// of the front camera is brighter than the same wall rough where its mirror image is the sky (the
// wall above the camera), and, on the ray tracer, no brighter where the mirror looks down at the
// ground, which hides the sky (the OpenGL backend traces no occlusion and shows the sky's horizon
// there too).
TEST_P(BackendTest, SmoothGlassMirrorsTheSky) {
  const Rig& rig = smallRig();
  const size_t front = 0;
  const RigCamera& cam = rig.cameras[front];
  const Eigen::Isometry3d T_W_B = pose(0.0, 0.0, 0.0);
  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
  const float wall_x = static_cast<float>(T_W_C.translation().x()) + 3.0f;  // 3 m ahead of the lens
  const auto render = [&](float roughness) {
    Scene scene;
    Material ground, glass;
    ground.base_colour = Eigen::Vector3f::Constant(0.3f);
    glass.base_colour = Eigen::Vector3f(0.03f, 0.035f, 0.04f);
    glass.roughness = roughness;
    scene.materials = {ground, glass};
    scene.sky_zenith = Eigen::Vector3f(0.25f, 0.35f, 0.6f);
    scene.sky_horizon = Eigen::Vector3f(0.6f, 0.65f, 0.75f);
    addGround(&scene, -30, -30, 30, 30, 0.0f, 4, 1.0f, SemanticClass::kDrivableGround, 0, "ground");
    addBox(&scene, {wall_x, -20.0f, 0.0f}, {wall_x + 0.3f, 20.0f, 5.0f}, SemanticClass::kWall, 1, "glass wall");
    RenderOptions o = noiseless();
    o.free_space = false;
    return make(scene, rig, o)->render(T_W_B, 0).cameras[front];
  };
  const CameraImages rough = render(1.0f), smooth = render(0.0f);
  const double z_cam = T_W_C.translation().z();
  double up[2] = {0, 0}, down[2] = {0, 0};
  int n_up = 0, n_down = 0;
  for (int v = 0; v < rough.rgb.rows; ++v)
    for (int u = 0; u < rough.rgb.cols; ++u) {
      if (rough.label.at<uint8_t>(v, u) != static_cast<uint8_t>(SemanticClass::kWall)) continue;
      Eigen::Vector3d b;
      if (!cam.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
      const Eigen::Vector3d d = T_W_C.linear() * b;
      if (d.x() < 0.3) continue;  // the wall's face only, not seen at grazing angles
      const double z = z_cam + (wall_x - T_W_C.translation().x()) / d.x() * d.z();
      const double g_rough = rough.rgb.at<cv::Vec3b>(v, u)[1], g_smooth = smooth.rgb.at<cv::Vec3b>(v, u)[1];
      if (z > z_cam + 0.5) {
        up[0] += g_rough, up[1] += g_smooth, ++n_up;
      } else if (z < z_cam - 0.2 && z > 0.1) {
        down[0] += g_rough, down[1] += g_smooth, ++n_down;
      }
    }
  ASSERT_GT(n_up, 500);
  ASSERT_GT(n_down, 500);
  std::printf("grey above: rough %.1f smooth %.1f; below: rough %.1f smooth %.1f\n", up[0] / n_up, up[1] / n_up,
              down[0] / n_down, down[1] / n_down);
  EXPECT_GT(up[1] / n_up, 1.5 * up[0] / n_up);
  if (GetParam() == RendererBackend::kEmbree) {
    EXPECT_LE(down[1] / n_down, down[0] / n_down + 0.5);
  } else {
    EXPECT_GT(down[1] / n_down, 1.5 * down[0] / n_down);
  }
}

TEST_P(BackendTest, FreeSpaceMatchesTheAnalyticFootprintWithinOneCell) {
  const Rig& rig = smallRig();
  Scene scene;
  scene.materials.push_back(Material{});
  addGround(&scene, -30, -30, 30, 30, 0.0f, 2, 1.0f, SemanticClass::kDrivableGround, 0, "ground");
  const Eigen::Vector3f lo(4.2f, -3.1f, 0.0f), hi(6.7f, -0.4f, 1.2f);
  addBox(&scene, lo, hi, SemanticClass::kVehicle, 0, "car");
  // A curb is an obstacle too, however low; a lane marking is free.
  addBox(&scene, {-2.0f, 3.0f, 0.0f}, {2.0f, 3.3f, 0.15f}, SemanticClass::kCurb, 0, "curb");
  addBox(&scene, {-2.0f, -2.0f, 0.0f}, {-1.8f, 2.0f, 0.003f}, SemanticClass::kLaneMarking, 0, "line");
  const Eigen::Isometry3d T_W_B = pose(0.3, -0.2, 0.35);
  const cv::Mat fs = make(scene, rig, noiseless())->render(T_W_B, 0).free_space;
  const BevGrid grid(rig.vehicle.footprintCentre());
  ASSERT_EQ(fs.rows, grid.size());
  const auto occupied = [&](const Eigen::Vector2d& p_W) {
    const bool in_car = p_W.x() >= lo.x() && p_W.x() <= hi.x() && p_W.y() >= lo.y() && p_W.y() <= hi.y();
    const bool in_curb = p_W.x() >= -2.0 && p_W.x() <= 2.0 && p_W.y() >= 3.0 && p_W.y() <= 3.3;
    return in_car || in_curb;
  };
  int checked = 0, occupied_cells = 0;
  for (int r = 0; r < fs.rows; ++r)
    for (int c = 0; c < fs.cols; ++c) {
      const uint8_t v = fs.at<uint8_t>(r, c);
      if (v == kBevEgo) continue;
      // Within one cell of the analytic footprint either answer is right.
      bool any_in = false, any_out = false;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const Eigen::Vector2d p_B = grid.pixelToBase(Eigen::Vector2d(c + dc, r + dr));
          const Eigen::Vector3d p_W = T_W_B * Eigen::Vector3d(p_B.x(), p_B.y(), 0.0);
          (occupied(p_W.head<2>()) ? any_in : any_out) = true;
        }
      if (any_in && any_out) continue;
      ++checked;
      occupied_cells += any_in;
      EXPECT_EQ(v, any_in ? kBevOccupied : kBevFree) << "row " << r << " col " << c;
    }
  EXPECT_GT(checked, 100000);
  EXPECT_GT(occupied_cells, 3000);  // the car and the curb are in view
  // The ego footprint is marked.
  const Eigen::Vector2d centre = grid.baseToPixel(rig.vehicle.footprintCentre());
  EXPECT_EQ(fs.at<uint8_t>(static_cast<int>(centre.y()), static_cast<int>(centre.x())), kBevEgo);
}

// A fine checkerboard far away renders to its mean grey, not to moire.
TEST_P(BackendTest, DistantCheckerboardRendersToItsMeanGrey) {
  const Rig& rig = smallRig();
  Scene scene;
  scene.textures.push_back(test_scenes::checkerTexture(256, 32));  // 32 x 32 squares per period
  Material m;
  m.base_colour_texture = 0;
  scene.materials.push_back(m);
  // Squares of 2.5 cm: far smaller than a pixel's footprint beyond a few metres.
  addGround(&scene, -60, -60, 60, 60, 0.0f, 8, 0.8f, SemanticClass::kDrivableGround, 0, "checker");
  scene.ambient = Eigen::Vector3f::Constant(static_cast<float>(M_PI));  // irradiance pi: radiance = albedo
  RenderOptions o = noiseless();
  o.sensor.exposure = 1.0f;
  o.free_space = false;
  const size_t front = 0;
  const CameraImages img = make(scene, rig, o)->render(pose(0, 0, 0.2), 0).cameras[front];
  const RigCamera& cam = rig.cameras[front];
  const Eigen::Isometry3d T_W_C = cam.T_B_C;
  // Pixels that see the ground between 10 and 40 m away.
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 0; v < img.rgb.rows; ++v)
    for (int u = 0; u < img.rgb.cols; ++u) {
      Eigen::Vector3d b;
      if (!cam.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
      const Eigen::Vector3d d = T_W_C.linear() * b;
      if (d.z() >= 0) continue;
      const double t = -T_W_C.translation().z() / d.z();
      if (t < 10.0 || t > 40.0) continue;
      const double g = img.rgb.at<cv::Vec3b>(v, u)[1];
      sum += g;
      sum2 += g * g;
      ++n;
    }
  ASSERT_GT(n, 2000);
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  // Mean albedo 0.5 in linear light, exposed at 1: sRGB 188.
  const double expected = 255.0 * linearToSrgb(0.5f);
  EXPECT_NEAR(mean, expected, 6.0);
  EXPECT_LT(sd, 8.0);  // aliasing would swing between 0 and 255
}

TEST(RendererTest, SunShadowFallsWhereGeometrySays) {
  const Rig& rig = smallRig();
  Scene scene = test_scenes::parkingLot(20);
  const Renderer renderer(scene, rig, noiseless());
  const Eigen::Isometry3d T_W_B = pose(-3.0, 0.0, 0.0);
  const size_t front = 0;
  const CameraImages img = renderer.renderCamera(front, T_W_B, 0);
  const RigCamera& cam = rig.cameras[front];
  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
  const Eigen::Vector3f l = scene.suns[0].direction_to_light;
  // Ground points whose segment towards the sun crosses a car box are in shadow.
  int lit = 0, shadowed = 0;
  double lit_sum = 0, shadow_sum = 0;
  for (int v = 0; v < img.rgb.rows; v += 2)
    for (int u = 0; u < img.rgb.cols; u += 2) {
      if (img.label.at<uint8_t>(v, u) != static_cast<uint8_t>(SemanticClass::kDrivableGround)) continue;
      Eigen::Vector3d b;
      if (!cam.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
      const Eigen::Vector3d d = T_W_C.linear() * b;
      const Eigen::Vector3d q = T_W_C.translation() - (T_W_C.translation().z() / d.z()) * d;
      bool in_shadow = false, near_edge = false;
      for (const Mesh& m : scene.meshes) {
        if (m.semantic_class != SemanticClass::kVehicle && m.semantic_class != SemanticClass::kWall) continue;
        Eigen::Vector3f blo, bhi;
        blo = bhi = m.positions[0];
        for (const auto& p : m.positions) {
          blo = blo.cwiseMin(p);
          bhi = bhi.cwiseMax(p);
        }
        // Where the shadow ray crosses the box's height range.
        for (float s : {0.02f, 0.0f, -0.02f}) {
          const Eigen::Vector3f lo2 = blo - Eigen::Vector3f::Constant(s), hi2 = bhi + Eigen::Vector3f::Constant(s);
          double t0 = 0, t1 = 1e9;
          bool hit = true;
          for (int k = 0; k < 3; ++k) {
            double a = (lo2[k] - q[k]) / l[k], c = (hi2[k] - q[k]) / l[k];
            if (a > c) std::swap(a, c);
            t0 = std::max(t0, a);
            t1 = std::min(t1, c);
            if (t0 > t1) hit = false;
          }
          if (s == 0.0f) in_shadow |= hit;
          if (s > 0.0f && hit) near_edge |= true;
          if (s < 0.0f && hit) near_edge = false;
        }
      }
      if (near_edge) continue;
      const double g = img.rgb.at<cv::Vec3b>(v, u)[1];
      if (in_shadow) {
        ++shadowed;
        shadow_sum += g;
      } else {
        ++lit;
        lit_sum += g;
      }
    }
  ASSERT_GT(shadowed, 100);
  ASSERT_GT(lit, 1000);
  EXPECT_LT(shadow_sum / shadowed, 0.75 * lit_sum / lit);
}

// A flat grey (albedo 0.5) drivable floor from -half to +half metres in x and y, no lights.
Scene greyFloor(float half) {
  Scene scene;
  Material grey;
  grey.base_colour = Eigen::Vector3f::Constant(0.5f);
  scene.materials.push_back(grey);
  addGround(&scene, -half, -half, half, half, 0.0f, 2, 1.0f, SemanticClass::kDrivableGround, 0, "floor");
  return scene;
}

// Ground lit by one lamp: irradiance h / (h^2 + rho^2)^(3/2) at rho from the lamp's foot.
TEST(RendererTest, LampLightFallsOffWithTheSquaredDistance) {
  Rig rig = smallRig();
  Scene scene = greyFloor(20.0f);
  PointLight lamp;
  lamp.position = Eigen::Vector3f(6.0f, 0.0f, 2.5f);
  lamp.intensity = Eigen::Vector3f::Constant(4.0f);
  scene.lamps.push_back(lamp);
  RenderOptions o = noiseless();
  const Renderer renderer(scene, rig, o);
  const size_t front = 0;
  const CameraImages img = renderer.renderCamera(front, Eigen::Isometry3d::Identity(), 0);
  const RigCamera& cam = rig.cameras[front];
  int checked = 0;
  for (int v = 0; v < img.rgb.rows; v += 7)
    for (int u = 0; u < img.rgb.cols; u += 7) {
      Eigen::Vector3d b;
      if (!cam.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
      const Eigen::Vector3d d = cam.T_B_C.linear() * b;
      if (d.z() >= -0.05) continue;
      const Eigen::Vector3d q = cam.T_B_C.translation() - (cam.T_B_C.translation().z() / d.z()) * d;
      const double h = 2.5, rho2 = (q.head<2>() - Eigen::Vector2d(6.0, 0.0)).squaredNorm();
      if (rho2 > 25.0) continue;
      const double E = 4.0 * h / std::pow(h * h + rho2, 1.5);
      const double expected = 0.5 / M_PI * E;  // radiance; exposure 1
      if (expected > 0.95 || expected < 0.02) continue;
      const double g = srgbToLinear(img.rgb.at<cv::Vec3b>(v, u)[1] / 255.0f);
      EXPECT_NEAR(g, expected, 0.02 * expected + 0.003) << "pixel " << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

// With nothing to cast shadows, how many lamps get shadow rays changes nothing: the strongest
// few (shadow rays, all visible) and the rest (unshadowed) add up to the same light. A grid of
// lamps with overlapping ranges, so that each floor point sees several, at different heights
// so that no two are equally strong.
TEST(RendererTest, ShadowedLampCountDoesNotChangeAnUnoccludedScene) {
  Rig rig = smallRig();
  Scene scene = greyFloor(30.0f);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      PointLight lamp;
      lamp.position = Eigen::Vector3f(4.0f * i + 0.3f * j, 4.0f * j, 2.5f + 0.05f * (i + 3) + 0.01f * j);
      lamp.intensity = Eigen::Vector3f(1.0f, 0.9f, 0.8f) * (0.6f + 0.02f * (i + j + 6));
      lamp.range = 9.0f;
      scene.lamps.push_back(lamp);
    }
  RenderOptions o = noiseless();
  std::vector<cv::Mat> images;
  for (const int shadowed : {0, 1, 2, 8}) {
    o.shadowed_lamps = shadowed;
    const Renderer renderer(scene, rig, o);
    images.push_back(renderer.renderCamera(0, Eigen::Isometry3d::Identity(), 0).rgb);
  }
  const double lit = cv::mean(images[0])[1];
  EXPECT_GT(lit, 20.0);  // the floor is lit, not black
  for (size_t k = 1; k < images.size(); ++k)
    EXPECT_LE(cv::norm(images[k], images[0], cv::NORM_INF), 1.0) << "image " << k;
}

TEST_P(BackendTest, BitwiseIdenticalWhateverTheThreadCount) {
  const Rig& rig = smallRig();
  const Scene scene = test_scenes::parkingLot(30);
  RenderOptions o;
  o.seed = 99;
  o.depth = true;
  const std::unique_ptr<FrameRenderer> made = make(scene, rig, o);
  const FrameRenderer& renderer = *made;
  const Eigen::Isometry3d T_W_B = pose(-2.0, 0.5, 0.2);
  RenderedFrame one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = renderer.render(T_W_B, 17);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = renderer.render(T_W_B, 17);
  }
  ASSERT_EQ(one.cameras.size(), two.cameras.size());
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() &&
           std::equal(a.datastart, a.dataend, b.datastart);
  };
  for (size_t i = 0; i < one.cameras.size(); ++i) {
    EXPECT_TRUE(same(one.cameras[i].rgb, two.cameras[i].rgb));
    EXPECT_TRUE(same(one.cameras[i].label, two.cameras[i].label));
    EXPECT_TRUE(same(one.cameras[i].range_mm, two.cameras[i].range_mm));
  }
  EXPECT_TRUE(same(one.free_space, two.free_space));
  // And the noise depends on the frame: another frame index gives other pixels.
  const RenderedFrame other = renderer.render(T_W_B, 18);
  EXPECT_FALSE(same(one.cameras[0].rgb, other.cameras[0].rgb));
  EXPECT_TRUE(same(one.cameras[0].label, other.cameras[0].label));
}

// Every SIMD target's shading gives the scalar one's bytes: the test lot with a second ground texture
// (96 texels a side, not a power of two, mirrored, so that packets hold two texture batches and
// the wraps' slow path runs), lamps and the sun, seen from a pose where the lot's edge and the
// patch cross many packets.
TEST(RendererTest, EverySimdTargetGivesTheScalarBytes) {
  Scene scene = test_scenes::parkingLot(30);
  scene.textures.push_back(test_scenes::checkerTexture(96, 12));
  Material patch;
  patch.base_colour_texture = static_cast<int>(scene.textures.size()) - 1;
  patch.wrap_s = patch.wrap_t = WrapMode::kMirroredRepeat;
  scene.materials.push_back(patch);
  addGround(&scene, -6.0f, -4.0f, 2.0f, 3.0f, 0.01f, 8, 1.7f, SemanticClass::kLaneMarking,
            static_cast<int>(scene.materials.size()) - 1, "patch");
  for (int k = 0; k < 3; ++k) {
    PointLight lamp;
    lamp.position = Eigen::Vector3f(-4.0f + 3.0f * k, 1.0f, 3.0f);
    lamp.intensity = Eigen::Vector3f(40.0f, 38.0f, 30.0f);
    scene.lamps.push_back(lamp);
  }
  RenderOptions o;
  o.seed = 5;
  o.depth = true;
  const Rig& rig = smallRig();
  const Eigen::Isometry3d T_W_B = pose(-2.0, 0.5, 0.4);
  const Renderer renderer(scene, rig, o);
  RenderedFrame scalar;
  {
    const ScopedSimdTarget on_scalar(supportedSimdTargets().back());
    scalar = renderer.render(T_W_B, 3);
  }
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && std::equal(a.datastart, a.dataend, b.datastart);
  };
  int targets = 0;
  forEachSimdTarget([&](const SimdTarget& t) {
    ++targets;
    const RenderedFrame f = renderer.render(T_W_B, 3);
    ASSERT_EQ(f.cameras.size(), scalar.cameras.size());
    for (size_t i = 0; i < f.cameras.size(); ++i) {
      EXPECT_TRUE(same(f.cameras[i].rgb, scalar.cameras[i].rgb)) << f.cameras[i].camera << " on " << t.name;
      EXPECT_TRUE(same(f.cameras[i].label, scalar.cameras[i].label)) << t.name;
      EXPECT_TRUE(same(f.cameras[i].range_mm, scalar.cameras[i].range_mm)) << t.name;
    }
    EXPECT_TRUE(same(f.free_space, scalar.free_space)) << t.name;
  });
  EXPECT_GE(targets, 2);
}

// Also at a size that is no multiple of the renderer's 16 x 4 tiles and 4 x 4 packets.
TEST_P(BackendTest, PixelsOutsideTheLensAreBlackAndInvalid) {
  for (const Rig& rig : {smallRig(), rigAtResolution(smallRig(), 168, 105, "test")}) {
    const Scene scene = test_scenes::parkingLot(10);
    const CameraImages img = make(scene, rig, RenderOptions{})->render(Eigen::Isometry3d::Identity(), 0).cameras[0];
    const RigCamera& cam = rig.cameras[0];
    ASSERT_EQ(img.rgb.cols, cam.model->width());
    ASSERT_EQ(img.rgb.rows, cam.model->height());
    int outside = 0, inside = 0;
    for (int v = 0; v < img.rgb.rows; ++v)
      for (int u = 0; u < img.rgb.cols; ++u) {
        if (cam.model->isValidPixel(Eigen::Vector2d(u, v))) {
          EXPECT_NE(img.label.at<uint8_t>(v, u), 0) << u << ", " << v;
          ++inside;
          continue;
        }
        ++outside;
        EXPECT_EQ(img.label.at<uint8_t>(v, u), 0);
        EXPECT_EQ(img.rgb.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 0));
      }
    EXPECT_GT(outside, img.rgb.total() / 200);  // the image circle's corners
    EXPECT_GT(inside, img.rgb.total() / 2);
  }
}

}  // namespace
}  // namespace vilivo::sim

namespace vilivo::sim {
namespace {

// Cameras share a ray table only where their lenses are the same: a rig of one lens at two
// sizes and another lens renders each camera at its own size, black exactly outside its own
// image circle, and the two alike cameras' images equal those of a rig of that lens alone.
TEST(RendererTest, CamerasWithOtherLensesKeepTheirOwnRays) {
  Rig rig = smallRig();
  rig.cameras[1].model = rig.cameras[1].model->scaled(0.25);  // 160 x 100
  rig.cameras[2].model = rig.cameras[2].model->scaled(0.2625);  // 168 x 105
  Rig alone = rig;
  alone.cameras = {rig.cameras[0], rig.cameras[3]};
  const Scene scene = test_scenes::parkingLot(10);
  const Eigen::Isometry3d T_W_B = pose(0.5, -1.0, 0.2);
  const RenderedFrame f = Renderer(scene, rig, noiseless()).render(T_W_B, 0);
  const RenderedFrame g = Renderer(scene, alone, noiseless()).render(T_W_B, 0);
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const CameraModel& model = *rig.cameras[c].model;
    const CameraImages& img = f.cameras[c];
    ASSERT_EQ(img.label.cols, model.width()) << c;
    ASSERT_EQ(img.label.rows, model.height()) << c;
    int wrong = 0;
    for (int v = 0; v < img.label.rows; ++v)
      for (int u = 0; u < img.label.cols; ++u)
        wrong += model.isValidPixel(Eigen::Vector2d(u, v)) != (img.label.at<uint8_t>(v, u) != 0);
    EXPECT_EQ(wrong, 0) << "camera " << c;
  }
  EXPECT_EQ(cv::norm(f.cameras[0].rgb, g.cameras[0].rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.cameras[3].rgb, g.cameras[1].rgb, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace vilivo::sim
