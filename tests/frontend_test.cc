// The front end on rendered frames: the sim's label images carried into the bird's-eye view
// against the sim's exact free space, the virtual LiDAR against the exact scan, features on the
// ground only.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>

#include "sim/render/renderer.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/se3.h"
#include "vilivo/frontend/free_space_segmenter.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/inspection.h"
#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/virtual_lidar.h"

namespace vilivo {
namespace {

const Rig& smallRig() {
  static const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  return rig;
}

// The test parking lot with its asphalt grain coarsened to about 3 cm, the scale a bird's-eye
// pixel resolves (the default 4 mm grain filters to a flat grey there).
const sim::Scene& scene() {
  static const sim::Scene s = [] {
    sim::Scene sc = sim::test_scenes::parkingLot();
    sc.textures[0] = sim::test_scenes::grainTexture(64, 7, 110, 60);
    return sc;
  }();
  return s;
}

Eigen::Isometry3d pose(double x, double y, double yaw) {
  return makeIsometry(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                      {x, y, 0.0});
}

struct Frame {
  SegmentationInput input;
  cv::Mat exact;  // the sim's exact bird's-eye free space
};

Frame render(const SurroundView& sv, const Eigen::Isometry3d& T_W_B, uint64_t frame) {
  static const sim::Renderer renderer(scene(), smallRig());
  const sim::RenderedFrame r = renderer.render(T_W_B, frame);
  Frame f;
  std::vector<cv::Mat> rgb;
  for (const sim::CameraImages& c : r.cameras) {
    rgb.push_back(c.rgb);
    f.input.labels.push_back(c.label);
  }
  f.input.frame = frame;
  f.input.surround_view = sv.render(rgb);
  f.exact = r.free_space;
  return f;
}

// Between the rows of parked cars, heading along the lane and turned 0.3 rad.
const std::vector<Eigen::Isometry3d>& poses() {
  static const std::vector<Eigen::Isometry3d> p{pose(0.0, 0.0, 0.0), pose(3.1, 0.4, 0.3)};
  return p;
}

// The ground-truth segmenter (labels through the table) agrees with the exact free space except
// where the inverse perspective mapping smears obstacles outward: measured IoU 0.852 and 0.860 on
// the two poses. The virtual LiDAR on it agrees with the exact scan: the nearest contour point
// of each bin is the foot of the obstacle, which the mapping keeps in place. Measured median
// range error 0.000 m on both (most bins keep the same pixel), p90 0.126 and 0.056 m (bins at
// the side of a car, where one camera's smear is seen from the scan origin).
TEST(FrontendTest, GroundTruthSegmenterScanMatchesTheExactScan) {
  const SurroundView sv(smallRig());
  const GroundTruthSegmenter seg(sv);
  const VirtualLidar lidar(sv.grid());
  for (size_t i = 0; i < poses().size(); ++i) {
    const Frame f = render(sv, poses()[i], i);
    const cv::Mat mask = seg.segment(f.input);
    const double iou = freeSpaceIoU(mask, f.exact);
    const LaserScan scan = lidar.scan(mask);
    const LaserScan exact = lidar.scan(f.exact);
    const ScanComparison c = compareScans(scan, exact);
    if (const char* dir = std::getenv("VILIVO_FRONTEND_DUMP")) {
      const std::string stem = std::string(dir) + "/pose" + std::to_string(i);
      cv::imwrite(stem + "_sv.png", f.input.surround_view);
      cv::imwrite(stem + "_overlay.png", drawMaskOverlay(f.input.surround_view, mask, f.exact));
      cv::imwrite(stem + "_scan.png", drawScan(sv.grid(), mask, scan, &exact));
    }
    std::printf("pose %zu: IoU %.4f, exact scan %zu rays, scan %zu, both %zu, median %.4f m, "
                "p90 %.4f m, mean %.4f m\n",
                i, iou, exact.validCount(), scan.validCount(), c.both_valid, c.median_abs_error,
                c.p90_abs_error, c.mean_abs_error);
    EXPECT_GT(iou, 0.8);
    EXPECT_GT(exact.validCount(), 100u);
    EXPECT_GT(c.both_valid, 0.9 * exact.validCount());
    EXPECT_LT(c.median_abs_error, 0.04);
  }
}

// The noisy segmenter lowers the IoU to that of a decent network and the scan error grows, but
// stays within a few pixels. Measured (seed 5): IoU 0.836 and 0.848 (clean 0.852, 0.860),
// median range error 0.113 and 0.089 m, p90 0.43 and 0.24 m.
TEST(FrontendTest, NoisySegmenterDegradesGracefully) {
  const SurroundView sv(smallRig());
  const GroundTruthSegmenter gt(sv);
  SegmentationNoiseParams p;
  p.seed = 5;
  const NoisySegmenter noisy(gt, p);
  const VirtualLidar lidar(sv.grid());
  for (size_t i = 0; i < poses().size(); ++i) {
    const Frame f = render(sv, poses()[i], i);
    const cv::Mat clean = gt.segment(f.input);
    const cv::Mat mask = noisy.segment(f.input);
    const double iou = freeSpaceIoU(mask, f.exact);
    const ScanComparison c = compareScans(lidar.scan(mask), lidar.scan(f.exact));
    std::printf("pose %zu: noisy IoU %.4f (clean %.4f), median %.4f m, p90 %.4f m\n", i, iou,
                freeSpaceIoU(clean, f.exact), c.median_abs_error, c.p90_abs_error);
    EXPECT_LT(iou, freeSpaceIoU(clean, f.exact));
    EXPECT_GT(iou, 0.75);
    EXPECT_LT(c.median_abs_error, 0.2);
  }
}

// ORB points only on real ground: each feature's ground point is free in the exact free space
// (none on a car). Measured: 458 and 469 features, all on free ground.
TEST(FrontendTest, FeaturesLieOnTheGround) {
  const SurroundView sv(smallRig());
  const GroundTruthSegmenter seg(sv);
  const GroundFeatureExtractor fx(sv.grid());
  for (size_t i = 0; i < poses().size(); ++i) {
    const Frame f = render(sv, poses()[i], i);
    const GroundFeatures g = fx.extract(f.input.surround_view, seg.segment(f.input));
    if (const char* dir = std::getenv("VILIVO_FRONTEND_DUMP"))
      cv::imwrite(std::string(dir) + "/pose" + std::to_string(i) + "_features.png",
                  drawFeatures(f.input.surround_view, g));
    size_t on_ground = 0;
    for (const GroundFeature& ft : g.features) {
      const Eigen::Vector2d px = sv.grid().baseToPixel(ft.p_B);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      on_ground += f.exact.at<uint8_t>(v, u) == sim::kBevFree;
    }
    std::printf("pose %zu: %zu features, %zu on free ground\n", i, g.features.size(), on_ground);
    EXPECT_GE(g.features.size(), 350u);
    EXPECT_GE(on_ground, g.features.size() - 2);
  }
}

}  // namespace
}  // namespace vilivo
