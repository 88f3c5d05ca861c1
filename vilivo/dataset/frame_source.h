// What the odometry reads of a sequence, wherever it comes from: a dataset folder on disk
// (DatasetReader) or frames rendered in the same process (sim's RenderedSequence), so that long
// experiments need not store their images.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vilivo/core/can_sample.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/tum.h"

namespace vilivo {

// The images of one frame, in rig order.
struct SequenceFrame {
  std::vector<cv::Mat> rgb;    // CV_8UC3 BGR; empty where the camera's image is missing or unreadable
  std::vector<cv::Mat> label;  // CV_8UC1 SemanticClass ids; empty where the sequence has none
  cv::Mat free_space;          // CV_8UC1 384 x 384 exact free space; empty where the sequence has none
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // The sequence's name in messages: its folder, or the scenario file it is rendered from.
  virtual const std::string& where() const = 0;
  virtual const Rig& rig() const = 0;
  virtual size_t frameCount() const = 0;
  virtual double timestamp(size_t frame) const = 0;
  virtual const std::vector<CanSample>& odometry() const = 0;
  virtual const Trajectory& groundTruth() const = 0;  // may be empty
  // Throws InputError for a frame out of range; a missing image is an empty Mat, not an error.
  virtual SequenceFrame frame(size_t frame) const = 0;
};

}  // namespace vilivo
