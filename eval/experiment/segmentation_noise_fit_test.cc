#include "eval/experiment/segmentation_noise_fit.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo::eval {
namespace {

// A drive along a strip of seeded random objects (walls, cars, poles and kerbs of 2-40 px
// thickness): frame f sees the strip's rows from f / 2 on, with the footprint in the middle.
TruthMasks drive(int frames) {
  cv::Mat strip(384 + frames, 384, CV_8UC1, cv::Scalar(kMaskFree));
  cv::RNG rng(12345);
  for (int k = 0; k < 18 + frames / 6; ++k) {
    const int w = rng.uniform(2, 40), h = rng.uniform(2, 60);
    const int x = rng.uniform(0, 384 - w), y = rng.uniform(0, strip.rows - h);
    if (rng.uniform(0, 3) == 0)
      cv::circle(strip, {x + w / 2, y + h / 2}, std::max(1, w / 2), cv::Scalar(kMaskObstacle), cv::FILLED);
    else
      strip(cv::Rect(x, y, w, h)).setTo(kMaskObstacle);
  }
  TruthMasks seq;
  for (int f = 0; f < frames; ++f) {
    cv::Mat m = strip(cv::Rect(0, f / 2, 384, 384)).clone();
    m(cv::Rect(167, 137, 50, 110)).setTo(kMaskUnobserved);
    seq.emplace_back(f, m);
  }
  return seq;
}

// The fit recovers a model's own parameters from its errors (another seed than the fit's),
// starting from the harsh preset. Measured: displacement 1.17 (1.2), exponent 1.84 (1.5),
// correlation 15.5 (16), blobs 2.82 (3), radius 4.12 (4), missed 0.78 (0.79).
TEST(SegmentationNoiseFit, RecoversTheModelsOwnParameters) {
  sim::SegmentationNoise truth = sim::SegmentationNoise::fromPreset("fitted");
  truth.boundary_displacement_px = 1.2;
  truth.boundary_range_exponent = 1.5;
  truth.boundary_correlation_px = 16.0;
  truth.false_obstacle_blobs = 3.0;
  truth.blob_radius_px = 4.0;
  truth.blob_range_exponent = 0.0;  // the drive's far ground is cars and walls: blobs land near
  const std::vector<TruthMasks> seqs = {drive(100)};
  const SegmentationErrorOptions o;
  const SegmentationErrors target = modelErrors(truth, 2, seqs, o);
  const SegmentationNoiseFit fit =
      fitSegmentationNoise(target, seqs, sim::SegmentationNoise::fromPreset("harsh"), 1, 8, o);
  ASSERT_EQ(fit.rounds.size(), 8u);
  for (const std::string& r : fit.rounds) std::printf("%s\n", r.c_str());
  const sim::SegmentationNoise& n = fit.noise;
  EXPECT_NEAR(n.boundary_displacement_px, truth.boundary_displacement_px, 0.3 * truth.boundary_displacement_px);
  EXPECT_NEAR(n.boundary_range_exponent, truth.boundary_range_exponent, 0.6);
  EXPECT_NEAR(n.boundary_correlation_px, truth.boundary_correlation_px, 0.35 * truth.boundary_correlation_px);
  EXPECT_NEAR(n.false_obstacle_blobs, truth.false_obstacle_blobs, 0.35 * truth.false_obstacle_blobs);
  EXPECT_NEAR(n.blob_radius_px, truth.blob_radius_px, 0.35 * truth.blob_radius_px);
  EXPECT_NEAR(n.missed_thin_probability, truth.missed_thin_probability, 0.15);
  // Flicker, period, static share and erosion limit trade off against each other on 100 frames
  // (each round moves them by a few tenths); the statistics they govern are checked below.
  // And the model with the fitted values reproduces the target's statistics.
  EXPECT_NEAR(fit.model.displacement_spread_px, target.displacement_spread_px, 0.15 * target.displacement_spread_px);
  EXPECT_NEAR(fit.model.temporal_correlation[0], target.temporal_correlation[0], 0.05);
  // The start was far from it.
  const SegmentationErrors harsh = modelErrors(sim::SegmentationNoise::fromPreset("harsh"), 1, seqs, o);
  EXPECT_GT(harsh.displacement_spread_px, 1.5 * target.displacement_spread_px);
}

TEST(SegmentationNoiseFit, YamlBlockParsesBack) {
  const sim::SegmentationNoise n = sim::SegmentationNoise::fromPreset("fitted");
  const std::string yaml = segmentationNoiseYaml(n);
  uint64_t seed = 0;
  const sim::SegmentationNoise back = sim::parseSegmentationNoise("seed: 5\n" + yaml, "fit.yaml", &seed);
  EXPECT_EQ(seed, 5u);
  EXPECT_NEAR(back.boundary_displacement_px, n.boundary_displacement_px, 0.005);
  EXPECT_NEAR(back.boundary_range_exponent, n.boundary_range_exponent, 0.005);
  EXPECT_NEAR(back.boundary_static_share, n.boundary_static_share, 0.005);
  EXPECT_NEAR(back.boundary_erosion_limit, n.boundary_erosion_limit, 0.005);
  EXPECT_EQ(back.boundary_period_frames, n.boundary_period_frames);
  EXPECT_NEAR(back.missed_thin_probability, n.missed_thin_probability, 0.005);
}

}  // namespace
}  // namespace vilivo::eval
