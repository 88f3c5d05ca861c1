#include "eval/experiment/scenario_noise.h"

#include <filesystem>

#include "vilivo/core/bev_grid.h"
#include "vilivo/core/file_io.h"

namespace vilivo::eval {

SegmentationNoiseParams frontEndNoise(const sim::SegmentationNoise& n, uint64_t seed) {
  SegmentationNoiseParams p;
  p.seed = seed;
  p.boundary_sigma_px = n.boundary_displacement_px;
  if (n.boundary_correlation_px > 0) p.boundary_length_px = n.boundary_correlation_px;
  p.flicker_sigma_px = n.flicker * 0.375 * n.boundary_displacement_px;
  p.false_blobs_per_frame = n.false_obstacle_blobs;
  p.blob_radius_min_px = 0.4 * n.blob_radius_px;
  p.blob_radius_max_px = 1.6 * n.blob_radius_px;
  p.thin_obstacle_px = n.missed_thin_width_px;
  p.miss_probability = n.missed_thin_probability;
  p.boundary_range_exponent = n.boundary_range_exponent;
  p.boundary_reference_px = 5.0 / (BevGrid::kPaperExtent / BevGrid::kPaperSize);
  p.boundary_period_frames = n.boundary_period_frames;
  p.boundary_static_share = n.boundary_static_share;
  p.boundary_erosion_limit = n.boundary_erosion_limit;
  p.blob_range_exponent = n.blob_range_exponent;
  return p;
}

SegmentationNoiseParams datasetNoise(const std::string& dataset_dir, const SegmentationNoiseParams& fallback) {
  const std::string path = (std::filesystem::path(dataset_dir) / "scenario.yaml").string();
  if (!std::filesystem::is_regular_file(path)) return fallback;
  uint64_t seed = 0;
  const sim::SegmentationNoise n = sim::parseSegmentationNoise(readFile(path), path, &seed);
  return frontEndNoise(n, seed);
}

}  // namespace vilivo::eval
