#include "vilivo/frontend/onnx_segmenter.h"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vilivo/core/error.h"

#ifndef VILIVO_SOURCE_DIR
#define VILIVO_SOURCE_DIR "."
#endif

namespace vilivo {

namespace {

std::string shapeText(const std::vector<int>& dims) {
  std::ostringstream os;
  for (size_t i = 0; i < dims.size(); ++i) os << (i ? " x " : "") << dims[i];
  return dims.empty() ? std::string("a scalar") : os.str();
}

std::vector<int> dimsOf(const cv::Mat& m) { return std::vector<int>(m.size.p, m.size.p + m.dims); }

// The first line of OpenCV's message, which holds the reason.
std::string reason(const cv::Exception& e) {
  std::string msg = e.err.empty() ? e.what() : e.err;
  const size_t nl = msg.find('\n');
  return nl == std::string::npos ? msg : msg.substr(0, nl);
}

// OpenCV reports a model it cannot read or run on its log before it throws; the InputError says
// it, so the log stays quiet meanwhile.
class QuietOpenCvLog {
 public:
  QuietOpenCvLog() : level_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCvLog() { cv::utils::logging::setLogLevel(level_); }

 private:
  cv::utils::logging::LogLevel level_;
};

}  // namespace

struct OnnxSegmenter::Net {
  cv::dnn::Net net;
};

std::string defaultOnnxModel() { return std::string(VILIVO_SOURCE_DIR) + "/vilivo/frontend/models/free-space-small.onnx"; }

OnnxSegmenter::OnnxSegmenter(const std::string& model_path, const SurroundView& view, int threads)
    : path_(model_path), view_(view), net_(std::make_unique<Net>()) {
  if (!std::filesystem::is_regular_file(model_path))
    throw InputError(model_path, "", "an ONNX model file", "no such file");
  const QuietOpenCvLog quiet;
  try {
    net_->net = cv::dnn::readNetFromONNX(model_path);
  } catch (const cv::Exception& e) {
    throw InputError(model_path, "", "an ONNX model", "a file OpenCV cannot read as one (" + reason(e) + ")");
  }
  if (net_->net.empty()) throw InputError(model_path, "", "an ONNX model", "an empty network");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  if (threads > 0) cv::setNumThreads(threads);
  // One trial run on a grey image checks both shapes.
  const int n = view.size();
  const std::vector<int> input = {1, 3, n, n};
  cv::Mat out;
  try {
    net_->net.setInput(cv::Mat(input, CV_32F, cv::Scalar(0.5)));
    out = net_->net.forward();
  } catch (const cv::Exception& e) {
    throw InputError(model_path, "input", "a model that takes " + shapeText(input) + " (RGB in [0, 1])",
                     "an error running it: " + reason(e));
  }
  const std::vector<int> dims = dimsOf(out);
  if (dims.size() != 4 || dims[0] != 1 || (dims[1] != 1 && dims[1] != 2) || dims[2] < 1 || dims[3] < 1)
    throw InputError(model_path, "output", "1 x 1 x H x W (free-space logit) or 1 x 2 x H x W (obstacle, free scores)",
                     shapeText(dims));
}

OnnxSegmenter::~OnnxSegmenter() = default;

cv::Mat OnnxSegmenter::freeProbability(const cv::Mat& surround_view) const {
  VILIVO_CHECK(surround_view.type() == CV_8UC3 && surround_view.rows == view_.size() &&
               surround_view.cols == view_.size());
  const cv::Mat blob = cv::dnn::blobFromImage(surround_view, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true,
                                              /*crop=*/false, CV_32F);
  cv::Mat out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    net_->net.setInput(blob);
    out = net_->net.forward().clone();
  }
  const int channels = out.size[1], h = out.size[2], w = out.size[3];
  cv::Mat p(h, w, CV_32F);
  const float* c0 = out.ptr<float>();
  const float* c1 = c0 + static_cast<size_t>(h) * w;
  for (int i = 0; i < h * w; ++i) {
    // Logistic of the free logit, or of the difference of the two scores (the two-class softmax).
    const float z = channels == 1 ? c0[i] : c1[i] - c0[i];
    p.ptr<float>()[i] = 1.0f / (1.0f + std::exp(-z));
  }
  if (h != view_.size() || w != view_.size()) cv::resize(p, p, cv::Size(view_.size(), view_.size()), 0, 0, cv::INTER_LINEAR);
  return p;
}

cv::Mat OnnxSegmenter::segment(const SegmentationInput& input) const {
  const cv::Mat p = freeProbability(input.surround_view);
  cv::Mat mask(p.size(), CV_8UC1);
  const cv::Mat& observed = view_.observedMask();
  for (int v = 0; v < p.rows; ++v)
    for (int u = 0; u < p.cols; ++u)
      mask.at<uint8_t>(v, u) = observed.at<uint8_t>(v, u) == kMaskUnobserved ? kMaskUnobserved
                               : p.at<float>(v, u) > 0.5f                    ? kMaskFree
                                                                             : kMaskObstacle;
  return mask;
}

}  // namespace vilivo
