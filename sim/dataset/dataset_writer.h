// Renders a scenario into a dataset folder (docs/dataset-format.md), resumably.
//
// The fixed files (scenario.yaml, calibration/rig.yaml, frames.csv, groundtruth.tum,
// odometry.csv, renderer.txt) are written first; a folder that already holds different ones is refused. Then
// every frame of the requested range whose files are not all present is rendered and written:
// each file atomically (a temporary beside it, renamed), so a frame is complete exactly when all
// of its files exist, and a run killed at any point resumes with the missing frames. Rendering is
// deterministic, so the result is byte-identical to an uninterrupted run. When every frame of the
// scenario is present, manifest.json is written last, with the SHA-256 of every other file.
//
// The work runs as a TBB pipeline: frames are rendered in order (the renderer is itself parallel)
// while the PNG/JPEG encoding and writing of earlier frames proceeds on the other threads.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>

#include "sim/render/frame_renderer.h"
#include "sim/trajectory/scenario.h"

namespace vilivo::sim {

struct WriterOptions {
  size_t first_frame = 0;                                    // --frames A:B renders [A, B)
  size_t end_frame = std::numeric_limits<size_t>::max();
  int threads = 0;                                           // 0: all cores
  int width = 0, height = 0;                                 // 0: the rig's resolution
  bool progress = false;                                     // a progress bar on stderr
  RendererBackend renderer = RendererBackend::kEmbree;       // --renderer
};

struct WriterResult {
  size_t frames = 0;           // in the scenario
  size_t rendered = 0;         // by this run
  size_t skipped = 0;          // already complete
  bool complete = false;       // manifest.json written (now or before)
  double seconds = 0.0;        // set-up (scene, trajectory, renderer), rendering and writing
  double frames_seconds = 0.0;  // of which the frames: rendering, encoding, writing
  double render_seconds = 0.0;  // of which inside Renderer::render (summed over frames)
};

// Throws InputError for a folder holding another dataset, a collision, an infeasible scenario or a
// resolution whose aspect differs from the rig's.
WriterResult writeDataset(const Scenario& scenario, const std::string& dir, const WriterOptions& options);

}  // namespace vilivo::sim
