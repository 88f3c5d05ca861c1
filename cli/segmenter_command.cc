// vilivo segmenter data | score | errors | fit: training data for a learned free-space segmenter, a
// segmenter's IoU on a scenario's path, its errors, and the noise model fitted to them.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "eval/experiment/scenario_noise.h"
#include "eval/experiment/segmentation_data.h"
#include "eval/experiment/segmentation_noise_fit.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/frontend/segmenters.h"

namespace vilivo::cli {

namespace {

// A dataset folder or a scenario rendered in memory, and the scenario's segmentation noise.
struct Sequence {
  std::unique_ptr<sim::Scenario> scenario;
  std::unique_ptr<FrameSource> source;
  SegmentationNoiseParams noise;
  std::string name;
};

Sequence openSequence(const std::string& input, const std::string& resolution, bool verify) {
  Sequence s;
  if (std::filesystem::is_directory(input)) {
    if (!resolution.empty())
      throw InputError(input, "--resolution", "a scenario file (a dataset's images have their size)");
    s.source = std::make_unique<DatasetReader>(input, /*allow_incomplete=*/false, verify);
    s.noise = eval::datasetNoise(input, s.noise);
    s.name = std::filesystem::path(input).lexically_normal().filename().string();
    if (s.name.empty()) s.name = std::filesystem::path(input).lexically_normal().parent_path().filename().string();
    return s;
  }
  int w = 0, h = 0;
  parseResolution(resolution, &w, &h);
  s.scenario = std::make_unique<sim::Scenario>(sim::loadScenario(input));
  s.noise = eval::frontEndNoise(s.scenario->segmentation_noise, s.scenario->seed);
  s.source = std::make_unique<sim::RenderedSequence>(*s.scenario, w, h);
  s.name = s.scenario->name;
  return s;
}

}  // namespace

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
              so.noise = eval::frontEndNoise(s.segmentation_noise, s.seed);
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

  struct ErrorsArgs {
    std::vector<std::string> inputs;
    std::string segmenter = "onnx", model, frames, resolution, output, start = "harsh";
    size_t every = 1;
    int rounds = 8;
    uint64_t seed = 1;
    bool no_verify = false;
  };
  const auto addInputs = [](CLI::App* c, ErrorsArgs* a) {
    c->add_option("INPUTS", a->inputs, "Dataset folders or scenario YAML files (rendered in memory)")->required();
    c->add_option("--model", a->model, "ONNX model (default: the shipped " + defaultOnnxModel() + ")");
    c->add_option("--every", a->every, "Every Nth frame (default 1: the temporal correlation needs neighbours)")
        ->check(CLI::PositiveNumber);
    c->add_option("--frames", a->frames, "A:B, the frames of each input (end exclusive)");
    c->add_option("--resolution", a->resolution, "Camera image size WxH for scenarios (the rig scaled)");
    c->add_option("-o,--output", a->output, "Also write the result as JSON to this file");
    addNoVerifyOption(c, &a->no_verify);
  };
  // The segmenter's errors pooled over the inputs (each measured apart, so that no temporal pair
  // spans two), and the inputs' label masks when `truths` is given.
  const auto measure = [](const ErrorsArgs& a, std::vector<eval::TruthMasks>* truths) {
    eval::SampleOptions o;
    o.every = a.every;
    if (!a.frames.empty()) parseFrames(a.frames, &o.first_frame, &o.end_frame);
    if (!a.output.empty()) {
      const std::string dir = std::filesystem::path(a.output).parent_path().string();
      requireWritableFolder(dir.empty() ? "." : dir);
    }
    eval::SegmentationErrorMeter meter;
    for (const std::string& input : a.inputs) {
      eval::SegmentationErrorMeter one(meter.options());
      const Sequence s = openSequence(input, a.resolution, !a.no_verify);
      SegmenterOptions so;
      so.name = a.segmenter;
      so.noise = s.noise;
      so.onnx_model = a.model;
      so.onnx_threads = 1;
      if (truths) truths->emplace_back();
      eval::measureSegmenter(*s.source, o, [&](const SurroundView& view) { return makeSegmenter(so, view); }, &one,
                             truths ? &truths->back() : nullptr);
      meter.merge(one);
      std::fprintf(stderr, "%s: %zu frames\n", s.name.c_str(), one.result().frames);
    }
    return meter.result();
  };

  auto ea = std::make_shared<ErrorsArgs>();
  CLI::App* errors = seg->add_subcommand(
      "errors", "A segmenter's errors against the carried labels, pooled over datasets or scenarios: boundary "
                "displacement and its correlations, false and missed obstacles (eval/experiment/segmentation_errors.h)");
  addInputs(errors, ea.get());
  errors->add_option("--segmenter", ea->segmenter, "onnx (default), noisy (each input's own noise) or ground-truth")
      ->check(CLI::IsMember(segmenterNames()));
  errors->callback([=] {
    *action = [=] {
      const eval::SegmentationErrors e = measure(*ea, nullptr);
      const eval::SegmentationErrorOptions options;
      std::printf("%s", eval::segmentationErrorsTable({{ea->segmenter, e}}, options).c_str());
      if (!ea->output.empty()) writeFileAtomic(ea->output, eval::segmentationErrorsJson(e, options));
      return 0;
    };
  });

  auto fa = std::make_shared<ErrorsArgs>();
  CLI::App* fit = seg->add_subcommand(
      "fit", "Fit the scenario's segmentation_noise to the ONNX network's errors on the inputs' frames (the method of "
             "simulated moments, eval/experiment/segmentation_noise_fit.h); prints the block and the errors of "
             "network, fit and start side by side");
  addInputs(fit, fa.get());
  fit->add_option("--rounds", fa->rounds, "Rounds of the fit (default 8)")->check(CLI::Range(0, 100));
  fit->add_option("--start", fa->start, "The preset the fit starts from (default harsh)")
      ->check(CLI::IsMember(sim::SegmentationNoise::presetNames()));
  fit->add_option("--seed", fa->seed, "The noise model's seed during the fit (default 1)");
  fit->callback([=] {
    *action = [=] {
      std::vector<eval::TruthMasks> truths;
      const eval::SegmentationErrors network = measure(*fa, &truths);
      const eval::SegmentationErrorOptions options;
      const sim::SegmentationNoise start = sim::SegmentationNoise::fromPreset(fa->start);
      const eval::SegmentationNoiseFit f =
          eval::fitSegmentationNoise(network, truths, start, fa->seed, fa->rounds, options);
      for (size_t r = 0; r < f.rounds.size(); ++r) std::fprintf(stderr, "round %zu: %s\n", r + 1, f.rounds[r].c_str());
      const eval::SegmentationErrors at_start = eval::modelErrors(start, fa->seed, truths, options);
      std::printf("%s\n", eval::segmentationNoiseYaml(f.noise).c_str());
      std::printf("%s", eval::segmentationErrorsTable({{"network", network}, {"fitted model", f.model},
                                                        {fa->start + " preset", at_start}},
                                                       options)
                            .c_str());
      if (!fa->output.empty()) {
        const std::string json = "{\n\"fitted_yaml\": " + nlohmann::json(eval::segmentationNoiseYaml(f.noise)).dump() +
                                 ",\n\"network\": " + eval::segmentationErrorsJson(network, options) +
                                 ",\n\"fitted_model\": " + eval::segmentationErrorsJson(f.model, options) +
                                 ",\n\"start_model\": " + eval::segmentationErrorsJson(at_start, options) + "}\n";
        writeFileAtomic(fa->output, json);
      }
      return 0;
    };
  });
}

}  // namespace vilivo::cli
