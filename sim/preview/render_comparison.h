// How closely two renders of the same instant agree: the cross-check of the two backends
// (frame_renderer.h), in a test and in the benchmark.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "sim/render/frame_renderer.h"
#include "sim/trajectory/scenario.h"

namespace vilivo::sim {

struct RenderAgreement {
  size_t valid_pixels = 0;       // inside the lens (the reference's label is not invalid)
  size_t compared_labels = 0;    // valid pixels away from the reference's label edges
  double label_agreement = 0.0;  // the fraction of compared_labels whose labels are equal
  double rgb_psnr_db = 0.0;      // over valid pixels and the three channels (inf when equal)
  size_t compared_cells = 0;     // bird's-eye cells away from the reference's free-space edges
  double free_space_agreement = 0.0;
};

// A pixel (cell) is "away from an edge" when every pixel within edge_margin of it (a square
// window) carries the same reference label. The frames must come from the same rig.
RenderAgreement compareRenders(const RenderedFrame& reference, const RenderedFrame& other,
                               int edge_margin = 1);

struct CrossCheckOptions {
  size_t first_frame = 0, end_frame = std::numeric_limits<size_t>::max(), every = 1;
  int width = 0, height = 0;  // 0 x 0: the rig's resolution
  bool lighting = false;      // the backends' lighting differs (no shadows in osmesa)
  std::string images_dir;     // when set: both renders and their difference, per frame, as PNG
};

struct CrossCheckFrame {
  size_t frame = 0;
  RenderAgreement agreement;
  double embree_ms = 0.0, osmesa_ms = 0.0;  // render() of the frame
};

// Renders frames of the scenario's path with both backends (its sensor model and seed) and
// compares them.
std::vector<CrossCheckFrame> crossCheck(const Scenario& scenario, const CrossCheckOptions& options);

}  // namespace vilivo::sim
