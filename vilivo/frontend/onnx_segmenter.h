// A learned free-space segmenter: any ONNX model run through OpenCV's DNN module on the
// surround view, as the paper runs ICNet.
//
// The convention a model must follow (docs/frontend.md), so that a model trained on a real car
// drops in:
//  - one input, 1 x 3 x H x W float32: the bird's-eye image as RGB scaled to [0, 1] (no mean or
//    standard deviation: normalise inside the model), H x W the surround view's size (384 x 384,
//    the paper's grid).
//  - one output, 1 x 1 x H' x W' (the logit of free space: free where it is > 0) or 1 x 2 x H' x W'
//    (scores of obstacle and free: free where the second is larger), resized back to the
//    surround view's size when H' x W' differs.
// The footprint and the ground no camera sees stay kMaskUnobserved whatever the model says.
//
// The model shipped with the project, vilivo/frontend/models/free-space-small.onnx, is trained by
// scripts/train_segmenter.py on the simulator's own labels (docs/frontend.md for the command, the
// seed and its validation IoU).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo {

class OnnxSegmenter final : public FreeSpaceSegmenter {
 public:
  // Loads and checks the model: a missing file, a file that is not ONNX, or input and output
  // shapes outside the convention are an InputError naming the file and the shapes. Keeps a
  // reference to `view`, which must outlive the segmenter. threads: OpenCV's worker threads for
  // inference (0: leave OpenCV's setting).
  OnnxSegmenter(const std::string& model_path, const SurroundView& view, int threads = 0);
  ~OnnxSegmenter() override;

  std::string name() const override { return "onnx"; }
  bool needsLabels() const override { return false; }
  cv::Mat segment(const SegmentationInput& input) const override;

  // The model's free-space probability (CV_32FC1, the surround view's size) of a bird's-eye image.
  cv::Mat freeProbability(const cv::Mat& surround_view) const;

  const std::string& modelPath() const { return path_; }

 private:
  struct Net;
  std::string path_;
  const SurroundView& view_;
  std::unique_ptr<Net> net_;
  mutable std::mutex mutex_;  // cv::dnn::Net::forward is not const
};

// The model that ships with the project (an absolute path into the source tree).
std::string defaultOnnxModel();

}  // namespace vilivo
