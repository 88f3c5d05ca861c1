// Fits the scenario-level segmentation noise (sim::SegmentationNoise) to a measured segmenter's
// errors, by the method of simulated moments: the noise model corrupts the very label masks the
// network was measured on, SegmentationErrorMeter measures the result the same way, and each
// parameter is moved by the statistic it governs, for a fixed number of rounds:
//  - boundary_displacement_px and boundary_range_exponent: a line through log std against
//    log range (the range bins), its level at 5 m and its slope;
//  - boundary_correlation_px: the distance at which the spatial correlation falls to 1/2;
//  - flicker: the decorrelation from one frame to the next (1 - the lag-1 correlation);
//  - boundary_period_frames: the lag at which the temporal correlation falls to half its lag-1 value;
//  - false_obstacle_blobs and blob_radius_px: the false obstacles' count and median radius;
//  - missed_thin_probability: the missed share of objects up to missed_thin_width_px thick, less
//    what the boundary displacement alone misses.
// missed_thin_width_px is kept as given. Deterministic: same masks, same start, same result.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "eval/experiment/segmentation_errors.h"
#include "sim/trajectory/scenario.h"

namespace vilivo::eval {

// The label masks of one sequence, in frame order (measureSegmenter's `truths`).
using TruthMasks = std::vector<std::pair<uint64_t, cv::Mat>>;

// The errors of the noise model with `noise` (seed `seed`) on those masks.
SegmentationErrors modelErrors(const sim::SegmentationNoise& noise, uint64_t seed,
                               const std::vector<TruthMasks>& sequences, const SegmentationErrorOptions& options);

struct SegmentationNoiseFit {
  sim::SegmentationNoise noise;  // the fitted parameters
  SegmentationErrors model;      // the model's errors with them
  std::vector<std::string> rounds;  // one line per round: the parameters it tried
};

SegmentationNoiseFit fitSegmentationNoise(const SegmentationErrors& target, const std::vector<TruthMasks>& sequences,
                                          const sim::SegmentationNoise& start, uint64_t seed, int rounds,
                                          const SegmentationErrorOptions& options);

// The parameters as a scenario's segmentation_noise block (docs/scenario-format.md).
std::string segmentationNoiseYaml(const sim::SegmentationNoise& noise);

}  // namespace vilivo::eval
