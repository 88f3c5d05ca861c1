#include "eval/experiment/segmentation_data.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "sim/dataset/rendered_sequence.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/progress.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo::eval {

void forEachSegmentationSample(const sim::Scenario& scenario, const SampleOptions& options,
                               const std::function<void(const SegmentationSample&, const SurroundView&)>& f) {
  const sim::RenderedSequence seq(scenario, options.width, options.height);
  const SurroundView view(seq.rig());
  const GroundTruthSegmenter truth(view);
  const size_t end = std::min(options.end_frame, seq.frameCount());
  for (size_t i = options.first_frame; i < end; i += std::max<size_t>(options.every, 1)) {
    const SequenceFrame frame = seq.frame(i);
    SegmentationSample s;
    s.frame = i;
    s.view = view.render(frame.rgb);
    SegmentationInput in;
    in.frame = i;
    in.surround_view = s.view;
    in.labels = frame.label;
    s.mask = truth.segment(in);
    s.exact = frame.free_space;
    s.labels = frame.label;
    f(s, view);
  }
}

size_t writeSegmentationSamples(const sim::Scenario& scenario, const SampleOptions& options, const std::string& dir) {
  std::filesystem::create_directories(dir);
  size_t n = 0;
  const auto write = [&](const std::string& path, const cv::Mat& m) {
    std::vector<uchar> png;
    cv::imencode(".png", m, png);
    writeFileAtomic(path, std::string(png.begin(), png.end()));
  };
  forEachSegmentationSample(scenario, options, [&](const SegmentationSample& s, const SurroundView&) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "/%06zu", s.frame);
    write(dir + stem + "_view.png", s.view);
    write(dir + stem + "_mask.png", s.mask);
    write(dir + stem + "_exact.png", s.exact);
    ++n;
  });
  return n;
}

SegmenterScore scoreSegmenter(
    const sim::Scenario& scenario, const SampleOptions& options,
    const std::function<std::unique_ptr<FreeSpaceSegmenter>(const SurroundView&)>& make) {
  SegmenterScore score;
  std::vector<double> ms;
  std::unique_ptr<FreeSpaceSegmenter> segmenter;
  forEachSegmentationSample(scenario, options, [&](const SegmentationSample& s, const SurroundView& view) {
    if (!segmenter) segmenter = make(view);
    SegmentationInput in;
    in.frame = s.frame;
    in.surround_view = s.view;
    in.labels = s.labels;
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat mask = segmenter->segment(in);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const double iou = freeSpaceIoU(mask, s.mask);
    score.iou_mask_mean += iou;
    score.iou_mask_min = std::min(score.iou_mask_min, iou);
    score.iou_exact_mean += freeSpaceIoU(mask, s.exact);
    ++score.frames;
  });
  if (score.frames) {
    score.iou_mask_mean /= score.frames;
    score.iou_exact_mean /= score.frames;
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    score.ms_median = ms[ms.size() / 2];
  }
  return score;
}

void measureSegmenter(const FrameSource& source, const SampleOptions& options,
                      const std::function<std::unique_ptr<FreeSpaceSegmenter>(const SurroundView&)>& make,
                      SegmentationErrorMeter* meter, std::vector<std::pair<uint64_t, cv::Mat>>* truths) {
  const SurroundView view(source.rig());
  const GroundTruthSegmenter truth(view);
  // One mask per obstacle class of the simulator's labels: everything else counted free.
  std::map<int, std::unique_ptr<GroundTruthSegmenter>> by_class;
  for (int c = 3; c <= 8; ++c) {
    std::array<bool, 256> only_c;
    only_c.fill(true);
    only_c[c] = false;
    by_class[c] = std::make_unique<GroundTruthSegmenter>(view, only_c);
  }
  const std::unique_ptr<FreeSpaceSegmenter> segmenter = make(view);
  const size_t end = std::min(options.end_frame, source.frameCount());
  const size_t every = std::max<size_t>(options.every, 1);
  ProgressBar progress("frames", end > options.first_frame ? (end - options.first_frame + every - 1) / every : 0);
  size_t done = 0;
  for (size_t i = options.first_frame; i < end; i += every) {
    const SequenceFrame frame = source.frame(i);
    bool labelled = !frame.label.empty();
    for (const cv::Mat& l : frame.label) labelled &= !l.empty();
    if (!labelled) throw InputError(source.where(), "labels", "label images for every camera (frame " + std::to_string(i) + ")");
    SegmentationInput in;
    in.frame = i;
    in.surround_view = view.render(frame.rgb);
    in.labels = frame.label;
    const cv::Mat t = truth.segment(in);
    std::map<int, cv::Mat> classes;
    for (const auto& [c, seg] : by_class) classes[c] = seg->segment(in) == kMaskObstacle;
    meter->add(i, t, segmenter->segment(in), classes);
    if (truths) truths->emplace_back(i, t);
    progress.update(++done);
  }
  progress.finish();
}

}  // namespace vilivo::eval
