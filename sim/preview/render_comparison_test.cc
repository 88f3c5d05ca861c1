#include "sim/preview/render_comparison.h"

#include <gtest/gtest.h>

#include "sim/trajectory/scenario.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/rig.h"

namespace vilivo::sim {
namespace {

// The two backends agree on the committed scenes (one frame along each scene's scenario, at the
// default 640x400): labels on at least 99 % of valid pixels away from label edges, RGB to at least
// 30 dB PSNR with lighting off (osmesa has no shadows), the free space on 99 % of the cells away
// from its edges. Measured at frame 400 when these bounds were set: labels 99.99-100 %, PSNR
// 31.6 (lot), 33.5 (garage), free space 100 %.
class CrossCheckTest : public ::testing::TestWithParam<const char*> {};

TEST_P(CrossCheckTest, BackendsAgreeOnTheCommittedScene) {
  const Scenario scenario = loadScenario(std::string("scenes/scenarios/") + GetParam() + ".yaml");
  CrossCheckOptions o;
  o.first_frame = 400;
  o.end_frame = 401;
  o.width = 640;
  o.height = 400;
  const std::vector<CrossCheckFrame> frames = crossCheck(scenario, o);
  ASSERT_EQ(frames.size(), 1u);
  const RenderAgreement& a = frames[0].agreement;
  EXPECT_GT(a.compared_labels, a.valid_pixels * 8 / 10);
  EXPECT_GE(a.label_agreement, 0.99);
  EXPECT_GE(a.rgb_psnr_db, 30.0);
  EXPECT_GT(a.compared_cells, 100000u);
  EXPECT_GE(a.free_space_agreement, 0.99);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CrossCheckTest,
                         ::testing::Values("demo-garage", "outdoor-park", "fig8-scan-poor", "fig8-feature-poor"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// The comparison itself: identical frames agree perfectly; a changed label or pixel shows.
TEST(RenderComparisonTest, MeasuresWhatDiffers) {
  RenderedFrame a;
  CameraImages c;
  c.rgb = cv::Mat(40, 40, CV_8UC3, cv::Scalar(100, 100, 100));
  c.label = cv::Mat(40, 40, CV_8UC1, cv::Scalar(static_cast<int>(SemanticClass::kDrivableGround)));
  c.label(cv::Rect(0, 0, 40, 5)).setTo(0);  // outside the lens
  a.cameras.push_back(c);
  a.free_space = cv::Mat(384, 384, CV_8UC1, cv::Scalar(kBevFree));
  RenderAgreement same = compareRenders(a, a);
  EXPECT_EQ(same.valid_pixels, 40u * 35u);
  EXPECT_DOUBLE_EQ(same.label_agreement, 1.0);
  EXPECT_TRUE(std::isinf(same.rgb_psnr_db));
  EXPECT_DOUBLE_EQ(same.free_space_agreement, 1.0);

  RenderedFrame b = a;
  b.cameras[0].rgb = a.cameras[0].rgb.clone();
  b.cameras[0].label = a.cameras[0].label.clone();
  b.free_space = a.free_space.clone();
  b.cameras[0].rgb += cv::Scalar(10, 10, 10);  // every valid pixel 10 DN off: 28.13 dB
  b.cameras[0].label.at<uint8_t>(20, 20) = static_cast<uint8_t>(SemanticClass::kWall);
  b.free_space(cv::Rect(0, 0, 384, 192)).setTo(kBevOccupied);
  const RenderAgreement d = compareRenders(a, b);
  EXPECT_NEAR(d.rgb_psnr_db, 10.0 * std::log10(255.0 * 255.0 / 100.0), 1e-9);
  EXPECT_NEAR(d.label_agreement, 1.0 - 1.0 / d.compared_labels, 1e-12);
  EXPECT_NEAR(d.free_space_agreement, 0.5, 0.01);
}

}  // namespace
}  // namespace vilivo::sim
