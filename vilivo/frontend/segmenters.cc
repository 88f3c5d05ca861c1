#include "vilivo/frontend/segmenters.h"

#include <algorithm>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

// The noisy segmenter with the ground truth it perturbs, owned together.
class OwnedNoisySegmenter final : public FreeSpaceSegmenter {
 public:
  OwnedNoisySegmenter(const SurroundView& view, const SegmentationNoiseParams& noise)
      : truth_(view), noisy_(truth_, noise) {}
  std::string name() const override { return noisy_.name(); }
  cv::Mat segment(const SegmentationInput& input) const override { return noisy_.segment(input); }

 private:
  GroundTruthSegmenter truth_;
  NoisySegmenter noisy_;
};

}  // namespace

const std::vector<std::string>& segmenterNames() {
  static const std::vector<std::string> names = {"ground-truth", "noisy", "onnx"};
  return names;
}

void checkSegmenterName(const std::string& name) {
  if (std::find(segmenterNames().begin(), segmenterNames().end(), name) == segmenterNames().end())
    throw InputError("", "--segmenter", "ground-truth, noisy or onnx", "'" + name + "'");
}

std::unique_ptr<FreeSpaceSegmenter> makeSegmenter(const SegmenterOptions& options, const SurroundView& view) {
  checkSegmenterName(options.name);
  if (options.name == "ground-truth") return std::make_unique<GroundTruthSegmenter>(view);
  if (options.name == "noisy") return std::make_unique<OwnedNoisySegmenter>(view, options.noise);
  if (options.name == "onnx")
    return std::make_unique<OnnxSegmenter>(options.onnx_model.empty() ? defaultOnnxModel() : options.onnx_model, view,
                                           options.onnx_threads);
  VILIVO_CHECK(false);  // checkSegmenterName covers every name
  return nullptr;
}

}  // namespace vilivo
