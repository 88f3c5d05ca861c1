// A scenario's segmentation_noise block (docs/scenario-format.md) as the parameters of the front
// end's noisy segmenter, so that `vilivo run` and `vilivo experiment --segmenter noisy` apply the
// errors the scenario asks for, keyed by the scenario's seed.
#pragma once

#include <cstdint>
#include <string>

#include "sim/trajectory/scenario.h"
#include "vilivo/frontend/noisy_segmenter.h"

namespace vilivo::eval {

// boundary_displacement_px and boundary_correlation_px: the slow boundary field's std and length;
// flicker scales a per-frame field (std flicker * 0.375 * displacement, the front end's default
// ratio); blob_radius_px is the mean of radii drawn in [0.4 r, 1.6 r]; the range exponent's
// reference is 5 m on the paper's bird's-eye grid.
SegmentationNoiseParams frontEndNoise(const sim::SegmentationNoise& noise, uint64_t seed);

// The noise of the dataset's scenario.yaml (the fitted preset when it has no segmentation_noise
// block), when the dataset has one; otherwise `fallback` unchanged.
SegmentationNoiseParams datasetNoise(const std::string& dataset_dir, const SegmentationNoiseParams& fallback);

}  // namespace vilivo::eval
