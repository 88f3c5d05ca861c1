#include "vilivo/frontend/surround_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vilivo/core/simd.h"
#include "vilivo/core/error.h"
#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo {
namespace {

const Rig& smallRig() {
  static const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  return rig;
}

// A smooth colour pattern on the ground, one phase per channel.
cv::Vec3d groundColour(const Eigen::Vector2d& g) {
  return {128 + 90 * std::sin(2 * M_PI * g.x() / 1.7) * std::cos(2 * M_PI * g.y() / 2.3),
          128 + 90 * std::cos(2 * M_PI * (g.x() + g.y()) / 2.9),
          128 + 90 * std::sin(2 * M_PI * g.y() / 1.9 + 0.5)};
}

// The image each camera would see of that ground (grey sky above the horizon), from the camera
// model's unprojection: independent of the surround view's table.
std::vector<cv::Mat> syntheticImages(const Rig& rig) {
  std::vector<cv::Mat> out;
  for (const RigCamera& c : rig.cameras) {
    cv::Mat img(c.model->height(), c.model->width(), CV_8UC3, cv::Scalar(200, 200, 200));
    const Eigen::Vector3d o = c.T_B_C.translation();
    for (int v = 0; v < img.rows; ++v)
      for (int u = 0; u < img.cols; ++u) {
        Eigen::Vector3d b;
        if (!c.model->unproject(Eigen::Vector2d(u, v), &b)) continue;
        const Eigen::Vector3d d = c.T_B_C.linear() * b;
        if (d.z() >= -1e-9) continue;
        const double t = -o.z() / d.z();
        const cv::Vec3d col = groundColour((o + t * d).head<2>());
        for (int k = 0; k < 3; ++k)
          img.at<cv::Vec3b>(v, u)[k] = cv::saturate_cast<uint8_t>(col[k]);
      }
    out.push_back(img);
  }
  return out;
}

// Every view points at the fisheye pixel whose ray meets the ground at the pixel's ground point
// (checked with the models' unprojection, the inverse of what built the table), at most two
// cameras blended a pixel, weights summing to one; the footprint and nothing else near it is masked.
TEST(SurroundViewTest, TableMatchesTheGroundGeometry) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  ASSERT_EQ(sv.size(), 384);
  size_t observed = 0, overlaps = 0, outside_footprint = 0;
  double worst = 0.0;
  for (int v = 0; v < sv.size(); ++v)
    for (int u = 0; u < sv.size(); ++u) {
      const auto taps = sv.taps(u, v);
      if (sv.inFootprint(u, v)) {
        EXPECT_TRUE(taps.empty());
        EXPECT_EQ(sv.observedMask().at<uint8_t>(v, u), kMaskUnobserved);
        continue;
      }
      ++outside_footprint;
      EXPECT_EQ(sv.observedMask().at<uint8_t>(v, u), taps.empty() ? kMaskUnobserved : kMaskFree);
      if (taps.empty()) continue;
      ++observed;
      const auto views = sv.views(u, v);
      overlaps += views.size() >= 2;
      ASSERT_LE(taps.size(), 2u);
      ASSERT_GE(views.size(), taps.size());
      double sum = 0.0;
      for (const auto& t : taps) sum += t.weight;
      for (const auto& t : views) {
        if ((u * 7 + v * 13) % 29) continue;  // unproject a sample of the views
        const RigCamera& c = rig.cameras[t.camera];
        Eigen::Vector3d b;
        ASSERT_TRUE(c.model->unproject(t.px, &b));
        const Eigen::Vector3d d = c.T_B_C.linear() * b, o = c.T_B_C.translation();
        ASSERT_LT(d.z(), 0.0);
        const Eigen::Vector2d g = (o - o.z() / d.z() * d).head<2>();
        worst = std::max(worst, (g - sv.grid().pixelToBase(Eigen::Vector2d(u, v))).norm());
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  EXPECT_LT(worst, 1e-6) << "metres between the tap's ground point and the pixel's";
  // The default rig sees 99.6 % of the ground around the car (vilivo calib show); overlaps at the
  // four corners.
  EXPECT_GT(static_cast<double>(observed) / outside_footprint, 0.99);
  EXPECT_GT(overlaps, 10000u);
}

// Pixels that blend two cameras: how many, and how far the farthest is from a pixel that the
// second camera has to itself.
struct SeamBands {
  size_t blended = 0;
  double farthest_m = 0.0;
  double largest_step = 0.0;  // of a camera's weight between neighbouring pixels along a row
};
SeamBands seamBands(const SurroundView& sv) {
  const int n = sv.size();
  cv::Mat best(n, n, CV_32S, cv::Scalar(-1));
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u)
      if (const auto t = sv.taps(u, v); !t.empty()) best.at<int>(v, u) = t[0].camera;
  SeamBands r;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const auto t = sv.taps(u, v);
      if (u + 1 < n) {
        const auto t1 = sv.taps(u + 1, v);
        if (!t.empty() && !t1.empty())
          for (size_t c = 0; c < sv.cameraCount(); ++c) {
            double w0 = 0, w1 = 0;
            for (const auto& x : t) w0 += x.camera == static_cast<int>(c) ? x.weight : 0;
            for (const auto& x : t1) w1 += x.camera == static_cast<int>(c) ? x.weight : 0;
            if (w0 > 0 && w1 > 0) r.largest_step = std::max(r.largest_step, std::abs(w0 - w1));
          }
      }
      if (t.size() < 2) continue;
      ++r.blended;
      EXPECT_LE(t[1].weight, t[0].weight);
      double nearest = 1e9;  // pixels to one where the second camera is the best
      for (int dv = -12; dv <= 12; ++dv)
        for (int du = -12; du <= 12; ++du) {
          const int x = u + du, y = v + dv;
          if (x >= 0 && y >= 0 && x < n && y < n && best.at<int>(y, x) == t[1].camera)
            nearest = std::min(nearest, std::hypot(du, dv));
        }
      // (13 pixels: none within the 12 searched)
      r.farthest_m = std::max(r.farthest_m, std::min(nearest, 13.0) * sv.grid().metresPerPixel());
    }
  return r;
}

// A seam is a narrow band: a camera is blended in only within half the band of where it is the
// best camera, its weight fades without steps, and the band is far smaller than the cross-fade
// in proportion to the cameras' weights (which spreads over metres, doubling every line a small
// calibration error moves); a band of 0 is a hard seam.
TEST(SurroundViewTest, SeamsAreNarrowBands) {
  const Rig& rig = smallRig();
  SurroundViewOptions o;
  ASSERT_EQ(o.seam, SeamBlend::kBand);
  ASSERT_DOUBLE_EQ(o.seam_band_m, 0.4);
  const SeamBands band = seamBands(SurroundView(rig, o));
  EXPECT_GT(band.blended, 500u) << "the four seams cross-fade";
  EXPECT_LE(band.farthest_m, 0.5 * o.seam_band_m + 1.5 * 0.04);
  // 0.15 at most on a seam of two cameras (a smoothstep over 10 pixels); a little more where
  // three cameras meet and the second is handed from one to the other.
  EXPECT_LT(band.largest_step, 0.25);
  o.seam = SeamBlend::kResolution;
  const SeamBands wide = seamBands(SurroundView(rig, o));
  EXPECT_GT(wide.blended, 4 * band.blended);
  EXPECT_GT(wide.farthest_m, 0.5);
  std::printf("seam bands: %zu pixels blended, %.2f m at most from the other camera's region, steps <= %.3f; "
              "the resolution-weighted blend: %zu, %.2f m, %.3f\n",
              band.blended, band.farthest_m, band.largest_step, wide.blended, wide.farthest_m, wide.largest_step);
  o.seam = SeamBlend::kBand;
  o.seam_band_m = 0.0;
  EXPECT_EQ(seamBands(SurroundView(rig, o)).blended, 0u);
}

// A constant image stays exactly constant (the fixed-point weights of a pixel sum to exactly
// 1 << 14), and the footprint gets its colour.
TEST(SurroundViewTest, ConstantImagesGiveAConstantView) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::vector<cv::Mat> images;
  for (const RigCamera& c : rig.cameras)
    images.emplace_back(c.model->height(), c.model->width(), CV_8UC3, cv::Scalar(17, 133, 251));
  const cv::Mat bev = sv.render(images);
  ASSERT_EQ(bev.type(), CV_8UC3);
  for (int v = 0; v < bev.rows; ++v)
    for (int u = 0; u < bev.cols; ++u) {
      const cv::Vec3b p = bev.at<cv::Vec3b>(v, u);
      if (sv.inFootprint(u, v)) {
        EXPECT_EQ(p, sv.options().footprint_colour);
      } else if (sv.observedMask().at<uint8_t>(v, u) == kMaskFree) {
        ASSERT_EQ(p, cv::Vec3b(17, 133, 251)) << u << "," << v;
      }
    }
}

// The surround view of a painted ground reproduces the paint at every pixel's ground point.
// Measured: median 0.49 grey levels; 99th percentile 0.86 within 5 m of the centre, 9.0 over the
// whole view (in the far corners a fisheye pixel covers decimetres of ground, and bilinear
// interpolation of a 1.7 m wavelength pattern sampled that coarsely errs by that much).
TEST(SurroundViewTest, ReproducesAPaintedGround) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  const cv::Mat bev = sv.render(syntheticImages(rig));
  std::vector<double> err, err_near;
  for (int v = 0; v < bev.rows; ++v)
    for (int u = 0; u < bev.cols; ++u) {
      if (sv.observedMask().at<uint8_t>(v, u) != kMaskFree) continue;
      const Eigen::Vector2d g = sv.grid().pixelToBase(Eigen::Vector2d(u, v));
      const cv::Vec3d want = groundColour(g);
      const bool near = (g - sv.grid().centre_B()).norm() < 5.0;
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(bev.at<cv::Vec3b>(v, u)[k] - want[k]);
        err.push_back(e);
        if (near) err_near.push_back(e);
      }
    }
  std::sort(err.begin(), err.end());
  std::sort(err_near.begin(), err_near.end());
  const double median = err[err.size() / 2], p99 = err[err.size() * 99 / 100];
  const double p99_near = err_near[err_near.size() * 99 / 100];
  std::printf("painted ground: median %.2f, p99 %.2f, p99 within 5 m %.2f grey levels\n", median,
              p99, p99_near);
  EXPECT_LT(median, 1.0);
  EXPECT_LT(p99_near, 2.0);
  EXPECT_LT(p99, 12.0);
  // Reusing the output buffer gives the same image.
  cv::Mat again = bev.clone();
  sv.render(syntheticImages(rig), &again);
  EXPECT_EQ(cv::norm(again, bev, cv::NORM_INF), 0.0);
}

// Labels go through the same table: free where the blended verdict of the cameras is free.
TEST(SurroundViewTest, LabelsToMaskUsesTheSameTable) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::array<bool, 256> free_class{};
  free_class[1] = true;
  std::vector<cv::Mat> labels;
  for (const RigCamera& c : rig.cameras)
    labels.emplace_back(c.model->height(), c.model->width(), CV_8UC1, cv::Scalar(1));
  // The left camera calls everything an obstacle: pixels where it dominates become obstacles,
  // those it does not see stay free.
  labels[2].setTo(cv::Scalar(6));
  const cv::Mat mask = sv.labelsToMask(labels, free_class);
  size_t checked = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const auto taps = sv.taps(u, v);
      if (taps.empty()) {
        ASSERT_EQ(mask.at<uint8_t>(v, u), kMaskUnobserved);
        continue;
      }
      double w_left = 0.0;
      for (const auto& t : taps) w_left += t.camera == 2 ? t.weight : 0.0;
      if (std::abs(w_left - 0.5) < 1e-3) continue;  // a tie, decided by rounding
      ASSERT_EQ(mask.at<uint8_t>(v, u), w_left > 0.5 ? kMaskObstacle : kMaskFree) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 100000u);
}

// Random labels: each tap reads the label of the fisheye pixel nearest to its point.
std::vector<cv::Mat> randomLabels(const Rig& rig, uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> labels;
  for (const RigCamera& c : rig.cameras) {
    labels.emplace_back(c.model->height(), c.model->width(), CV_8UC1);
    rng.fill(labels.back(), cv::RNG::UNIFORM, 0, 4);
  }
  return labels;
}

TEST(SurroundViewTest, LabelsToMaskReadsTheNearestPixel) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::array<bool, 256> free_class{};
  free_class[1] = free_class[2] = true;
  const std::vector<cv::Mat> labels = randomLabels(rig, 5);
  const cv::Mat mask = sv.labelsToMask(labels, free_class);
  size_t checked = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      double w_free = 0.0;
      const auto taps = sv.taps(u, v);
      for (const auto& t : taps) {
        const cv::Mat& l = labels[t.camera];
        const int x = std::clamp(static_cast<int>(std::lround(t.px.x())), 0, l.cols - 1);
        const int y = std::clamp(static_cast<int>(std::lround(t.px.y())), 0, l.rows - 1);
        w_free += free_class[l.at<uint8_t>(y, x)] ? t.weight : 0.0;
      }
      if (taps.empty() || std::abs(w_free - 0.5) < 1e-3) continue;
      ASSERT_EQ(mask.at<uint8_t>(v, u), w_free > 0.5 ? kMaskFree : kMaskObstacle) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 100000u);
}

// The one-pass render with labels gives the bytes of render() and labelsToMask(), also from
// images that are not continuous and into a reused output.
TEST(SurroundViewTest, RenderWithLabelsIsRenderAndLabelsToMask) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::array<bool, 256> free_class{};
  free_class[1] = true;
  std::vector<cv::Mat> images = syntheticImages(rig), labels = randomLabels(rig, 9);
  for (cv::Mat* m : {&images[1], &labels[3]}) {
    cv::Mat wide(m->rows, m->cols + 3, m->type(), cv::Scalar::all(77));
    m->copyTo(wide.colRange(1, m->cols + 1));
    *m = wide.colRange(1, m->cols + 1);
    ASSERT_FALSE(m->isContinuous());
  }
  const cv::Mat bev = sv.render(images), mask = sv.labelsToMask(labels, free_class);
  cv::Mat bev2(5, 5, CV_8UC3), mask2;
  sv.render(images, labels, free_class, &bev2, &mask2);
  EXPECT_EQ(cv::norm(bev, bev2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(mask, mask2, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(mask == kMaskFree), 10000);
  EXPECT_GT(cv::countNonZero(mask == kMaskObstacle), 10000);
}

// Every SIMD target's walk gives the scalar one's images and masks, together and apart.
TEST(SurroundViewTest, EverySimdTargetGivesTheScalarBytes) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::array<bool, 256> free_class{};
  free_class[1] = free_class[3] = true;
  for (const uint64_t seed : {1, 2, 3}) {
    std::vector<cv::Mat> images = syntheticImages(rig);
    cv::RNG rng(seed);
    for (cv::Mat& im : images) {
      cv::Mat noise(im.size(), im.type());
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      cv::addWeighted(im, 0.5, noise, 0.5, 0.0, im);
    }
    const std::vector<cv::Mat> labels = randomLabels(rig, seed);
    cv::Mat bev_scalar, mask_scalar;
    {
      const ScopedSimdTarget scalar(supportedSimdTargets().back());
      ASSERT_EQ(currentSimdTarget().name, "scalar");
      sv.render(images, labels, free_class, &bev_scalar, &mask_scalar);
    }
    EXPECT_GT(cv::countNonZero(mask_scalar == kMaskFree), 10000);
    EXPECT_GT(cv::countNonZero(mask_scalar == kMaskUnobserved), 1000);  // the footprint
    int targets = 0;
    forEachSimdTarget([&](const SimdTarget& t) {
      SCOPED_TRACE(t.name);
      ++targets;
      cv::Mat bev, mask;
      sv.render(images, labels, free_class, &bev, &mask);
      EXPECT_EQ(cv::norm(bev, bev_scalar, cv::NORM_INF), 0.0) << seed;
      EXPECT_EQ(cv::norm(mask, mask_scalar, cv::NORM_INF), 0.0) << seed;
      EXPECT_EQ(cv::norm(sv.render(images), bev_scalar, cv::NORM_INF), 0.0) << seed;
      EXPECT_EQ(cv::norm(sv.labelsToMask(labels, free_class), mask_scalar, cv::NORM_INF), 0.0) << seed;
    });
    EXPECT_GE(targets, 2);  // a vector target and scalar, on every CPU this builds for
  }
}

// The ground-truth segmenter takes labels already carried into the view for its own free
// classes, and carries the labels itself otherwise.
TEST(SurroundViewTest, GroundTruthSegmenterTakesLabelsInViewForItsClasses) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  const GroundTruthSegmenter truth(sv);
  SegmentationInput in;
  in.labels = randomLabels(rig, 4);
  in.labels_in_view = cv::Mat(sv.size(), sv.size(), CV_8UC1, cv::Scalar(kMaskFree));
  in.labels_in_view_classes = defaultFreeClasses();
  EXPECT_EQ(cv::countNonZero(truth.segment(in) != kMaskFree), 0);
  in.labels_in_view_classes[7] = true;  // another set of classes: not this segmenter's mask
  const cv::Mat carried = truth.segment(in);
  EXPECT_EQ(cv::norm(carried, sv.labelsToMask(in.labels, defaultFreeClasses()), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(carried == kMaskObstacle), 1000);
}

TEST(SurroundViewTest, RequireSurroundCamerasNamesTheMissingCamera) {
  Rig rig = smallRig();
  EXPECT_NO_THROW(requireSurroundCameras(rig, "rig.yaml"));
  rig.cameras.erase(rig.cameras.begin() + 2);  // left
  try {
    requireSurroundCameras(rig, "rig.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "rig.yaml");
    EXPECT_NE(std::string(e.what()).find("'left'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vilivo
