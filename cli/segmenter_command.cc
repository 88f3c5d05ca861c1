// vilivo segmenter data | score: training data for a learned free-space segmenter, and a
// segmenter's IoU on a scenario's path.
#include <opencv2/core.hpp>

#include <cstdio>
#include <memory>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "eval/experiment/scenario_noise.h"
#include "eval/experiment/segmentation_data.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/error.h"
#include "vilivo/frontend/segmenters.h"

namespace vilivo::cli {

void addSegmenterCommands(CLI::App& app, Action* action) {
  CLI::App* seg = app.add_subcommand("segmenter", "The free-space segmenter: training data and scores");
  seg->require_subcommand(1);

  struct DataArgs {
    std::vector<std::string> scenarios;
    std::string output, frames, resolution;
    size_t every = 10;
  };
  auto da = std::make_shared<DataArgs>();
  CLI::App* data = seg->add_subcommand(
      "data", "Write surround views of scenarios' paths with their exact free-space masks (OUT/<scenario>/<frame>_view.png, "
              "_mask.png: carried labels, 0 obstacle / 128 unobserved / 255 free; _exact.png: geometric free space)");
  data->add_option("SCENARIOS", da->scenarios, "Scenario YAML files")->required();
  data->add_option("-o,--output", da->output, "Output folder")->required();
  data->add_option("--every", da->every, "Every Nth camera frame (default 10)")->check(CLI::PositiveNumber);
  data->add_option("--frames", da->frames, "A:B, the frames to sample (end exclusive)");
  data->add_option("--resolution", da->resolution, "Camera image size WxH (the rig scaled, same aspect)");
  data->callback([=] {
    *action = [=] {
      eval::SampleOptions o;
      o.every = da->every;
      if (!da->frames.empty()) parseFrames(da->frames, &o.first_frame, &o.end_frame);
      parseResolution(da->resolution, &o.width, &o.height);
      for (const std::string& path : da->scenarios) {
        const sim::Scenario s = sim::loadScenario(path);
        const size_t n = eval::writeSegmentationSamples(s, o, da->output + "/" + s.name);
        std::printf("%s: %zu samples in %s/%s\n", path.c_str(), n, da->output.c_str(), s.name.c_str());
      }
      return 0;
    };
  });

  struct ScoreArgs {
    std::vector<std::string> scenarios;
    std::string segmenter = "onnx", model, frames, resolution;
    size_t every = 10;
    int threads = 1;
  };
  auto sa = std::make_shared<ScoreArgs>();
  CLI::App* score = seg->add_subcommand(
      "score", "IoU of a segmenter on scenarios' paths, against the carried labels and the geometric free space");
  score->add_option("SCENARIOS", sa->scenarios, "Scenario YAML files")->required();
  score->add_option("--segmenter", sa->segmenter, "onnx (default), noisy or ground-truth")
      ->check(CLI::IsMember(segmenterNames()));
  score->add_option("--model", sa->model, "ONNX model (default: the shipped " + defaultOnnxModel() + ")");
  score->add_option("--every", sa->every, "Every Nth camera frame (default 10)")->check(CLI::PositiveNumber);
  score->add_option("--frames", sa->frames, "A:B, the frames to score (end exclusive)");
  score->add_option("--resolution", sa->resolution, "Camera image size WxH (the rig scaled, same aspect)");
  score->add_option("--threads", sa->threads, "Inference threads (default 1, as on the car's one core)")
      ->check(CLI::Range(1, 1024));
  score->callback([=] {
    *action = [=] {
      eval::SampleOptions o;
      o.every = sa->every;
      if (!sa->frames.empty()) parseFrames(sa->frames, &o.first_frame, &o.end_frame);
      parseResolution(sa->resolution, &o.width, &o.height);
      std::printf("%-24s %7s %10s %10s %10s %9s\n", "scenario", "frames", "IoU mask", "IoU exact", "min mask", "ms/frame");
      for (const std::string& path : sa->scenarios) {
        const sim::Scenario s = sim::loadScenario(path);
        const eval::SegmenterScore r =
            eval::scoreSegmenter(s, o, [&](const SurroundView& view) -> std::unique_ptr<FreeSpaceSegmenter> {
              SegmenterOptions so;
              so.name = sa->segmenter;
              if (s.segmentation_noise.given) so.noise = eval::frontEndNoise(s.segmentation_noise, s.seed);
              so.onnx_model = sa->model;
              so.onnx_threads = sa->threads;
              return makeSegmenter(so, view);
            });
        std::printf("%-24s %7zu %10.4f %10.4f %10.4f %9.2f\n", s.name.c_str(), r.frames, r.iou_mask_mean,
                    r.iou_exact_mean, r.iou_mask_min, r.ms_median);
      }
      return 0;
    };
  });
}

}  // namespace vilivo::cli
