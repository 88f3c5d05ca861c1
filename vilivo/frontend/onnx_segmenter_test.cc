#include "vilivo/frontend/onnx_segmenter.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vilivo/core/error.h"
#include "vilivo/core/rig.h"
#include "vilivo/frontend/segmenters.h"

namespace vilivo {
namespace {

const SurroundView& view() {
  static const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  static const SurroundView v(rig);
  return v;
}

// The message of the InputError that constructing a segmenter from `path` throws.
std::string loadError(const std::string& path) {
  try {
    OnnxSegmenter s(path, view());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OnnxSegmenterTest, BadModelsAreErrorsNamingTheFileAndTheShapes) {
  const std::string missing = "tests/data/onnx/no-such-model.onnx";
  std::string e = loadError(missing);
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  const std::string garbage = (std::filesystem::temp_directory_path() / ("not-onnx-" + std::to_string(::getpid()) + ".onnx")).string();
  std::ofstream(garbage) << "this is a text file, not a protobuf\n";
  e = loadError(garbage);
  EXPECT_NE(e.find(garbage), std::string::npos) << e;
  EXPECT_NE(e.find("expected an ONNX model"), std::string::npos) << e;
  std::filesystem::remove(garbage);

  // A model that wants one channel: the input shape the convention gives is named.
  e = loadError("tests/data/onnx/one-channel-input.onnx");
  EXPECT_NE(e.find("one-channel-input.onnx: input"), std::string::npos) << e;
  EXPECT_NE(e.find("1 x 3 x 384 x 384"), std::string::npos) << e;
  // A model with three output channels: the shape found is named.
  e = loadError("tests/data/onnx/three-class-output.onnx");
  EXPECT_NE(e.find("three-class-output.onnx: output"), std::string::npos) << e;
  EXPECT_NE(e.find("1 x 3 x 384 x 384"), std::string::npos) << e;
}

TEST(OnnxSegmenterTest, UnknownSegmenterNameIsAnError) {
  SegmenterOptions o;
  o.name = "icnet";
  EXPECT_THROW(makeSegmenter(o, view()), InputError);
}

// The shipped model runs on any image and keeps the footprint and unseen ground unobserved.
TEST(OnnxSegmenterTest, ShippedModelKeepsUnobservedPixels) {
  const OnnxSegmenter s(defaultOnnxModel(), view(), 1);
  EXPECT_FALSE(s.needsLabels());
  SegmentationInput in;
  in.surround_view = cv::Mat(view().size(), view().size(), CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat mask = s.segment(in);
  ASSERT_EQ(mask.size(), in.surround_view.size());
  const cv::Mat& observed = view().observedMask();
  int unobserved = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const uint8_t m = mask.at<uint8_t>(v, u);
      if (observed.at<uint8_t>(v, u) == kMaskUnobserved) {
        EXPECT_EQ(m, kMaskUnobserved);
        ++unobserved;
      } else {
        EXPECT_TRUE(m == kMaskFree || m == kMaskObstacle);
      }
    }
  EXPECT_GT(unobserved, 1000);  // the footprint at least
  const cv::Mat p = s.freeProbability(in.surround_view);
  double lo, hi;
  cv::minMaxLoc(p, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

}  // namespace
}  // namespace vilivo
