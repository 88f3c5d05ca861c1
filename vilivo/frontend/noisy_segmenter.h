// A seeded model of a segmentation network's errors on the surround view (the paper stresses
// that its ICNet free space is noisy). Applied to the mask of a base segmenter (normally the
// GroundTruthSegmenter), in this order:
//  1. missed thin obstacles: an obstacle component whose thickness (twice its largest inscribed
//     radius) is at most thin_obstacle_px is labelled free with probability miss_probability,
//     drawn afresh every frame (poles and kerbs come and go);
//  2. boundary displacement: every boundary moves along its normal by d(x, y) pixels (positive
//     grows the obstacles), d = bias + g(r) (a smooth random field that drifts slowly over the
//     frames + a weaker field drawn afresh every frame, the flicker); g(r) = (r / r_ref)^p of the
//     distance r from the view's centre (p = 0: the same spread everywhere; a network sees the
//     far ground in fewer fisheye pixels and errs more there, docs/segmenters.md); implemented
//     on the signed distance to the boundary: a pixel is free when signed_distance > d, except
//     an obstacle's core (deeper than boundary_erosion_limit x its largest depth), which stays;
//  3. false obstacle blobs: a Poisson number of filled ellipses per frame, placed in free space
//     (shadows, stains and glare that a network mistakes for obstacles), new every frame, more
//     of them far from the car with a blob range exponent.
// Footprint and unseen ground (kMaskUnobserved) are kept as they are.
//
// Every draw comes from CounterRng(seed, RandomStream::kSegmentationNoise, key, substream, index)
// with substreams 0 slow field (key: the drift epoch), 1 flicker field (key: frame), 2 blobs
// (key: frame), 3 misses (key: frame, index: the component's first pixel), 4 the static part of
// the slow field (key 0): the noise of a frame
// is a pure function of the seed, the frame index and the input mask.
#pragma once

#include <cstdint>

#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo {

struct SegmentationNoiseParams {
  uint64_t seed = 0;
  // Boundary displacement, bird's-eye pixels (0.04 m).
  double boundary_bias_px = 0.0;       // mean; > 0 grows obstacles
  double boundary_sigma_px = 2.0;      // std of the slow field
  double boundary_length_px = 32.0;    // its correlation length (node spacing)
  int boundary_period_frames = 25;     // it drifts from one draw to the next over this many frames
  double boundary_static_share = 0.0;  // the share of its variance that never drifts (one draw)
  // An obstacle's pixels deeper than this share of its largest inscribed radius never turn free
  // by displacement (1: no limit, objects can be eroded away).
  double boundary_erosion_limit = 1.0;
  double flicker_sigma_px = 0.75;      // std of the per-frame field
  double flicker_length_px = 12.0;
  // The spread's growth with range: both fields scaled by (r / boundary_reference_px)^exponent
  // (so the sigmas above hold at that range), r in pixels from the view's centre.
  double boundary_range_exponent = 0.0;
  double boundary_reference_px = 125.0;
  // False obstacle blobs.
  double false_blobs_per_frame = 1.0;  // Poisson mean
  double blob_radius_min_px = 2.0;
  double blob_radius_max_px = 7.0;
  // Where they land: centres with an area density proportional to r^exponent, r the distance from
  // the view's centre (0: uniform; a network invents obstacles in the far, blurred ground).
  double blob_range_exponent = 0.0;
  // Missed thin obstacles.
  double thin_obstacle_px = 4.0;
  double miss_probability = 0.3;

  // No noise at all: the output equals the base segmenter's.
  static SegmentationNoiseParams none();
};

class NoisySegmenter final : public FreeSpaceSegmenter {
 public:
  // Keeps a reference to `base`, which must outlive this.
  NoisySegmenter(const FreeSpaceSegmenter& base, const SegmentationNoiseParams& params);
  std::string name() const override { return "noisy"; }
  cv::Mat segment(const SegmentationInput& input) const override {
    return corrupt(base_.segment(input), input.frame);
  }
  // The noise model on its own, for a given mask and frame.
  cv::Mat corrupt(const cv::Mat& mask, uint64_t frame) const;
  const SegmentationNoiseParams& params() const { return params_; }

 private:
  const FreeSpaceSegmenter& base_;
  SegmentationNoiseParams params_;
  cv::Mat gain_;  // g(r) of the paper's view size, when the range exponent is not 0
};

}  // namespace vilivo
