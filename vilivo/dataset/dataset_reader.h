// Reads a dataset in the layout of docs/dataset-format.md: what the odometry needs (images,
// calibration, CAN odometry) and, where present, the simulator's ground truth. It knows nothing
// of sim/, so real recordings in the same layout read the same way.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vilivo/core/can_sample.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/tum.h"
#include "vilivo/dataset/frame_source.h"

namespace vilivo {

class FileBytes;

class DatasetReader final : public FrameSource {
 public:
  // Throws InputError naming the file and field for a missing or malformed part. An incomplete
  // dataset (no manifest.json) is an error unless allow_incomplete. With verify, every file read
  // (the text files here, each image when it is read) is checked against the manifest's SHA-256 and
  // one that differs is an InputError naming it: a run on a dataset edited after its render fails
  // instead of measuring something else (about 0.2 ms a frame at 320x200, docs/guarantees.md).
  explicit DatasetReader(const std::string& dir, bool allow_incomplete = false, bool verify = true);

  const std::string& dir() const { return dir_; }
  const std::string& where() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  size_t frameCount() const override { return timestamps_.size(); }
  double timestamp(size_t frame) const override { return timestamps_.at(frame); }
  const std::vector<CanSample>& odometry() const override { return odometry_; }
  // Empty for a recording without ground truth.
  const Trajectory& groundTruth() const override { return ground_truth_; }
  // All images of a frame; an RGB image that is missing or unreadable is left empty (the
  // odometry goes on with the other cameras), a corrupt label or free-space image throws.
  SequenceFrame frame(size_t frame) const override;

  // The images of a frame. Throw InputError naming the file for a missing or corrupt image or
  // one of the wrong size; label/freeSpace return an empty Mat when the dataset has none.
  cv::Mat rgb(const std::string& camera, size_t frame) const;    // CV_8UC3, BGR
  cv::Mat label(const std::string& camera, size_t frame) const;  // CV_8UC1
  cv::Mat freeSpace(size_t frame) const;                         // CV_8UC1, 384 x 384

  std::string rgbPath(const std::string& camera, size_t frame) const;
  // Whether the dataset has label images (a rendered one; a recording has none).
  bool hasLabels() const { return has_labels_; }
  // The camera images the manifest says a simulated dropout left out (docs/dataset-format.md):
  // their absence is the scenario's, not damage.
  size_t droppedImages() const { return dropped_images_; }
  // The RGB image's file, its hash checked (for exports that copy it as it is).
  std::string rgbBytes(const std::string& camera, size_t frame) const;

 private:
  std::string dir_;
  Rig rig_;
  std::vector<double> timestamps_;
  std::vector<CanSample> odometry_;
  Trajectory ground_truth_;
  std::string rgb_extension_ = ".png";
  size_t dropped_images_ = 0;
  bool has_labels_ = false;
  std::map<std::string, std::string> hashes_;  // the manifest's files, when verifying

  std::string rgbFile(const std::string& camera, size_t frame) const;  // relative to dir_
  cv::Mat readImage(const std::string& rel, int flags, int type, int width, int height, bool missing_ok) const;
  cv::Mat decodeImage(const std::string& rel, int flags, int type, int width, int height, const FileBytes& bytes) const;
  // Throw InputError when the manifest lists rel with another hash; files it does not list pass.
  void checkHash(const std::string& rel, const uint8_t* data, size_t size) const;
  // A file's bytes, read once: checked against the manifest, then handed to its parser.
  std::string checkedText(const std::string& rel, std::string bytes) const;
};

// "000042": the file stem of a frame.
std::string frameStem(size_t frame);

}  // namespace vilivo
