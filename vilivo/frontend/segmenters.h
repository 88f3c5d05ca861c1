// The free-space segmenters by name, as the command line and the pipeline choose them:
// "ground-truth" and "noisy" (the simulator's stand-ins, which need the dataset's labels) and
// "onnx" (a learned model, onnx_segmenter.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/onnx_segmenter.h"

namespace vilivo {

struct SegmenterOptions {
  std::string name = "noisy";
  SegmentationNoiseParams noise;  // noisy
  std::string onnx_model;         // onnx; empty: defaultOnnxModel()
  int onnx_threads = 0;           // onnx; 0: OpenCV's setting
};

const std::vector<std::string>& segmenterNames();
// Throws InputError (field --segmenter) unless `name` is one of segmenterNames().
void checkSegmenterName(const std::string& name);

// Throws InputError for an unknown name (field --segmenter) or a bad model (onnx_segmenter.h).
// Keeps a reference to `view`.
std::unique_ptr<FreeSpaceSegmenter> makeSegmenter(const SegmenterOptions& options, const SurroundView& view);

}  // namespace vilivo
