// Surround view per frame on one core: four 640x400 fisheye images into the 384x384 bird's-eye
// view (target: <= 2 ms a frame), and the other per-frame steps of the front end for scale.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vilivo/core/counter_rng.h"
#include "vilivo/frontend/free_space_segmenter.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/masked_orb.h"
#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/onnx_segmenter.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/virtual_lidar.h"

namespace vilivo {
namespace {

const Rig& smallRig() {
  static const Rig rig = loadRig("scenes/rigs/default-640x400.yaml");
  return rig;
}

std::vector<cv::Mat> noiseImages(const Rig& rig) {
  std::vector<cv::Mat> out;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    cv::Mat img(rig.cameras[c].model->height(), rig.cameras[c].model->width(), CV_8UC3);
    cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
    out.push_back(img);
  }
  return out;
}

// Arg 0: the seam bands (the default); 1: the resolution-weighted cross-fade (two taps on most pixels).
void BM_SurroundView640x400(benchmark::State& state) {
  cv::setNumThreads(1);
  const Rig& rig = smallRig();
  SurroundViewOptions o;
  if (state.range(0) == 1) o.seam = SeamBlend::kResolution;
  const SurroundView sv(rig, o);
  const std::vector<cv::Mat> images = noiseImages(rig);
  cv::Mat out;
  for (auto _ : state) {
    sv.render(images, &out);
    benchmark::DoNotOptimize(out.data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SurroundView640x400)->Unit(benchmark::kMillisecond)->Arg(0)->Arg(1);

// The ground-truth segmenter's step: four label images into the bird's-eye free-space mask.
void BM_LabelsToMask640x400(benchmark::State& state) {
  const Rig& rig = smallRig();
  const SurroundView sv(rig);
  std::vector<cv::Mat> labels;
  for (const cv::Mat& img : noiseImages(rig)) {
    cv::Mat l;
    cv::extractChannel(img, l, 0);
    labels.push_back(l / 26);  // classes 0..9
  }
  const std::array<bool, 256> free_classes = defaultFreeClasses();
  for (auto _ : state) benchmark::DoNotOptimize(sv.labelsToMask(labels, free_classes).data);
}
BENCHMARK(BM_LabelsToMask640x400)->Unit(benchmark::kMillisecond);

void BM_SurroundViewTableBuild(benchmark::State& state) {
  const Rig& rig = smallRig();
  for (auto _ : state) {
    SurroundView sv(rig);
    benchmark::DoNotOptimize(&sv);
  }
}
BENCHMARK(BM_SurroundViewTableBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

cv::Mat parkingMask() {
  cv::Mat m(384, 384, CV_8UC1, cv::Scalar(kMaskFree));
  m(cv::Rect(162, 132, 60, 120)).setTo(kMaskUnobserved);
  m(cv::Rect(0, 0, 384, 40)).setTo(kMaskObstacle);
  m(cv::Rect(40, 150, 50, 110)).setTo(kMaskObstacle);
  m(cv::Rect(290, 120, 50, 110)).setTo(kMaskObstacle);
  return m;
}

void BM_VirtualLidar(benchmark::State& state) {
  cv::setNumThreads(1);
  const VirtualLidar lidar(BevGrid(Eigen::Vector2d(1.35, 0.0)));
  const cv::Mat m = parkingMask();
  for (auto _ : state) benchmark::DoNotOptimize(lidar.scan(m).range.data());
}
BENCHMARK(BM_VirtualLidar)->Unit(benchmark::kMillisecond);

class Fixed final : public FreeSpaceSegmenter {
 public:
  std::string name() const override { return "fixed"; }
  cv::Mat segment(const SegmentationInput&) const override { return parkingMask(); }
};

void BM_NoisySegmenter(benchmark::State& state) {
  cv::setNumThreads(1);
  const Fixed base;
  const NoisySegmenter n(base, SegmentationNoiseParams{});
  const cv::Mat m = parkingMask();
  uint64_t f = 0;
  for (auto _ : state) benchmark::DoNotOptimize(n.corrupt(m, f++).data);
}
BENCHMARK(BM_NoisySegmenter)->Unit(benchmark::kMillisecond);

void BM_GroundFeatures(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat bev(384, 384, CV_8UC3);
  cv::randu(bev, cv::Scalar::all(0), cv::Scalar::all(255));
  const GroundFeatureExtractor fx(BevGrid(Eigen::Vector2d(1.35, 0.0)));
  const cv::Mat m = parkingMask();
  for (auto _ : state) benchmark::DoNotOptimize(fx.extract(bev, m).features.data());
}
BENCHMARK(BM_GroundFeatures)->Unit(benchmark::kMillisecond);

// The detector alone on ground-like grain (blurred noise: corners everywhere, as on asphalt) under
// the parking mask: MaskedOrb against the cv::ORB it reproduces, same parameters and inputs.
cv::Mat groundGrain() {
  cv::Mat g(384, 384, CV_8UC1);
  cv::randu(g, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.3);
  return g;
}

void BM_MaskedOrb(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat grey = groundGrain(), m = parkingMask() == kMaskFree;
  const MaskedOrb orb(GroundFeatureParams{}.orb(), grey.size());
  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  for (auto _ : state) {
    orb.detectAndCompute(grey, m, k, d);
    benchmark::DoNotOptimize(d.data);
  }
  state.counters["keypoints"] = static_cast<double>(k.size());
}
BENCHMARK(BM_MaskedOrb)->Unit(benchmark::kMillisecond);

void BM_CvOrb(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat grey = groundGrain(), m = parkingMask() == kMaskFree;
  const OrbParams p = GroundFeatureParams{}.orb();
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(p.max_features, p.scale_factor, p.levels,
                                               p.edge_threshold, 0, 2, cv::ORB::HARRIS_SCORE,
                                               p.patch_size, p.fast_threshold);
  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  for (auto _ : state) {
    orb->detectAndCompute(grey, m, k, d);
    benchmark::DoNotOptimize(d.data);
  }
  state.counters["keypoints"] = static_cast<double>(k.size());
}
BENCHMARK(BM_CvOrb)->Unit(benchmark::kMillisecond);

// The shipped ONNX model on one core (the paper: ICNet at 7 frames/s on a Drive PX2), 384 x 384.
void BM_OnnxSegmenter384(benchmark::State& state) {
  cv::setNumThreads(1);
  const SurroundView view(smallRig());
  const OnnxSegmenter s(defaultOnnxModel(), view, 1);
  SegmentationInput in;
  in.surround_view = view.render(noiseImages(smallRig()));
  for (auto _ : state) benchmark::DoNotOptimize(s.segment(in).data);
}
BENCHMARK(BM_OnnxSegmenter384)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace vilivo

// main(): vilivo/core/bench_main.cc (VILIVO_SIMD_TARGET).
