#include "sim/preview/render_comparison.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "sim/scene/gltf_loader.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/scene/semantic_class.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

bool awayFromEdge(const cv::Mat& label, int x, int y, int margin) {
  const uint8_t centre = label.at<uint8_t>(y, x);
  for (int v = y - margin; v <= y + margin; ++v)
    for (int u = x - margin; u <= x + margin; ++u) {
      if (u < 0 || v < 0 || u >= label.cols || v >= label.rows) return false;
      if (label.at<uint8_t>(v, u) != centre) return false;
    }
  return true;
}

}  // namespace

RenderAgreement compareRenders(const RenderedFrame& reference, const RenderedFrame& other,
                               int edge_margin) {
  VILIVO_CHECK(reference.cameras.size() == other.cameras.size());
  RenderAgreement a;
  size_t equal_labels = 0;
  double squared_error = 0.0;
  for (size_t c = 0; c < reference.cameras.size(); ++c) {
    const CameraImages& r = reference.cameras[c];
    const CameraImages& o = other.cameras[c];
    VILIVO_CHECK(r.label.size() == o.label.size() && r.rgb.size() == o.rgb.size());
    for (int y = 0; y < r.label.rows; ++y)
      for (int x = 0; x < r.label.cols; ++x) {
        const uint8_t lr = r.label.at<uint8_t>(y, x);
        if (lr == static_cast<uint8_t>(SemanticClass::kInvalid)) continue;
        ++a.valid_pixels;
        const uint8_t* pr = r.rgb.ptr<uint8_t>(y) + 3 * x;
        const uint8_t* po = o.rgb.ptr<uint8_t>(y) + 3 * x;
        for (int k = 0; k < 3; ++k) {
          const double d = static_cast<double>(pr[k]) - po[k];
          squared_error += d * d;
        }
        if (!awayFromEdge(r.label, x, y, edge_margin)) continue;
        ++a.compared_labels;
        if (o.label.at<uint8_t>(y, x) == lr) ++equal_labels;
      }
  }
  a.label_agreement = a.compared_labels ? static_cast<double>(equal_labels) / a.compared_labels : 0.0;
  const double mse = a.valid_pixels ? squared_error / (3.0 * a.valid_pixels) : 0.0;
  a.rgb_psnr_db = mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();

  if (!reference.free_space.empty() && !other.free_space.empty()) {
    VILIVO_CHECK(reference.free_space.size() == other.free_space.size());
    size_t equal = 0;
    for (int y = 0; y < reference.free_space.rows; ++y)
      for (int x = 0; x < reference.free_space.cols; ++x) {
        if (!awayFromEdge(reference.free_space, x, y, edge_margin)) continue;
        ++a.compared_cells;
        if (reference.free_space.at<uint8_t>(y, x) == other.free_space.at<uint8_t>(y, x)) ++equal;
      }
    a.free_space_agreement = a.compared_cells ? static_cast<double>(equal) / a.compared_cells : 0.0;
  }
  return a;
}

namespace {

void writeImage(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> png;
  cv::imencode(".png", image, png);
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}

// Both renders side by side over their absolute difference, amplified 4x.
cv::Mat comparisonImage(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff, top, out;
  cv::absdiff(a, b, diff);
  diff.convertTo(diff, -1, 4.0);
  cv::hconcat(a, b, top);
  cv::Mat pad(diff.rows, diff.cols, diff.type(), cv::Scalar::all(0));
  cv::Mat bottom;
  cv::hconcat(diff, pad, bottom);
  cv::vconcat(top, bottom, out);
  return out;
}

}  // namespace

std::vector<CrossCheckFrame> crossCheck(const Scenario& scenario, const CrossCheckOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Scene scene = loadGltfScene(scenario.scene_path);
  const ScenarioSequence seq = buildSequence(scenario, scene, options.width, options.height);
  RenderOptions ro = renderOptions(scenario);
  ro.lighting = options.lighting;
  ro.depth = false;
  ro.backend = RendererBackend::kEmbree;
  const std::unique_ptr<FrameRenderer> embree = makeRenderer(scene, seq.rig, ro);
  ro.backend = RendererBackend::kOsMesa;
  const std::unique_ptr<FrameRenderer> osmesa = makeRenderer(scene, seq.rig, ro);
  if (!options.images_dir.empty()) std::filesystem::create_directories(options.images_dir);

  std::vector<CrossCheckFrame> out;
  const size_t end = std::min(options.end_frame, seq.ground_truth.size());
  for (size_t f = options.first_frame; f < end; f += std::max<size_t>(options.every, 1)) {
    const Eigen::Isometry3d& T_W_B = seq.ground_truth[f].T_W_B;
    CrossCheckFrame r;
    r.frame = f;
    auto t0 = Clock::now();
    const RenderedFrame a = embree->render(T_W_B, f);
    r.embree_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    t0 = Clock::now();
    const RenderedFrame b = osmesa->render(T_W_B, f);
    r.osmesa_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    r.agreement = compareRenders(a, b);
    if (!options.images_dir.empty()) {
      char stem[32];
      std::snprintf(stem, sizeof stem, "%06zu", f);
      for (size_t c = 0; c < a.cameras.size(); ++c) {
        const std::string base = options.images_dir + "/" + stem + "_" + a.cameras[c].camera;
        writeImage(base + "_rgb.png", comparisonImage(a.cameras[c].rgb, b.cameras[c].rgb));
        cv::Mat la, lb;
        a.cameras[c].label.convertTo(la, CV_8U, 20);
        b.cameras[c].label.convertTo(lb, CV_8U, 20);
        writeImage(base + "_label.png", comparisonImage(la, lb));
      }
      writeImage(options.images_dir + "/" + stem + "_free_space.png", comparisonImage(a.free_space, b.free_space));
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace vilivo::sim
