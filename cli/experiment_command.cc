// vilivo experiment: the odometry in several modes over a scenario (rendered on the fly, nothing
// stored but the results) or a dataset folder, evaluated into a results tree for the dashboard.
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "vilivo/frontend/segmenters.h"
#include "eval/experiment/scenario_noise.h"
#include "eval/experiment/experiment.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/trajectory/scenario.h"
#include "sim/preview/scene_preview.h"
#include "vilivo/core/file_io.h"
#include <opencv2/imgcodecs.hpp>
#include "vilivo/core/error.h"
#include "vilivo/core/path_policy.h"
#include "vilivo/core/progress.h"
#include "vilivo/dataset/dataset_reader.h"

namespace vilivo::cli {

namespace {

struct ExperimentArgs {
  std::string input, output, name, run, commit, segmenter, frames, resolution, renderer, model;
  std::vector<std::string> modes = {"scan", "feature", "fused", "odometry"};
  uint64_t seed = 0;
  int threads = 0;
  bool no_ransac = false, no_ba = false, no_odometry_check = false;
  std::string fusion = "information", noise_preset;
  bool allow_missing = false;
  bool no_verify = false;
  SurroundViewChoice surround_view;
  std::string sweep;
};

// --sweep FIELD=A:B:N: the field and the N values from A to B (N >= 2; A and B themselves).
void parseSweep(const std::string& spec, std::string* field, std::vector<double>* values) {
  const std::string what = "FIELD=A:B:N (a scenario field, N >= 2 values from A to B, e.g. perturbations.dropouts.rate=0:0.2:5)";
  const size_t eq = spec.rfind('=');
  if (eq == std::string::npos || eq == 0) throw InputError("", "--sweep", what, "'" + spec + "'");
  *field = spec.substr(0, eq);
  const std::string range = spec.substr(eq + 1);
  double a = 0, b = 0;
  int n = 0;
  char tail = 0;
  if (std::sscanf(range.c_str(), "%lf:%lf:%d%c", &a, &b, &n, &tail) != 3 || !std::isfinite(a) || !std::isfinite(b) ||
      n < 2 || n > 1000)
    throw InputError("", "--sweep", what, "'" + spec + "'");
  values->clear();
  for (int i = 0; i < n; ++i) values->push_back(a + (b - a) * i / (n - 1));
}

// RESULTS/<scenario>+<field>_<value>/: the field's brackets as '_' (a folder name has letters,
// digits and _.+- only).
std::string sweepFolder(const eval::ExperimentOptions::SweepPoint& p) {
  char v[32];
  std::snprintf(v, sizeof v, "%g", p.value);
  std::string name = p.scenario + "+" + p.field + "_" + v;
  for (char& c : name)
    if (c == '[' || c == ']') c = '_';
  checkPathComponent(name, "--sweep", "the sweep point's folder name");
  return name;
}

// One run of the modes: over the dataset a.input, or over `scenario` rendered on the fly.
int runPoint(const ExperimentArgs& a, eval::ExperimentOptions o, bool seed_given, std::unique_ptr<sim::Scenario> scenario,
             const eval::ExperimentOptions::SweepPoint& sweep, const std::string& run_name) {
  std::unique_ptr<FrameSource> source;
  std::string name;
  bool declared_dropouts = false;  // the dataset's manifest lists dropped images
  if (std::filesystem::is_directory(a.input)) {
    if (!a.resolution.empty())
      throw InputError(a.input, "--resolution", "a scenario file (a dataset's images have their size)");
    if (!a.renderer.empty())
      throw InputError(a.input, "--renderer", "a scenario file (a dataset is rendered already)");
    auto dataset = std::make_unique<DatasetReader>(a.input, /*allow_incomplete=*/false, /*verify=*/!a.no_verify);
    o.odometry.segmenter = segmenterForDataset(a.segmenter, dataset->hasLabels(), "noisy", a.input);
    declared_dropouts = dataset->droppedImages() > 0;
    source = std::move(dataset);
    o.odometry.noise = eval::datasetNoise(a.input, o.odometry.noise);
    name = std::filesystem::path(a.input).lexically_normal().filename().string();
    if (name.empty()) name = std::filesystem::path(a.input).lexically_normal().parent_path().filename().string();
  } else {
    int w = 0, h = 0;
    parseResolution(a.resolution, &w, &h);
    if (seed_given) {  // before anything is drawn from it
      scenario->seed = a.seed;
      if (!scenario->perturbations.own_seed) scenario->perturbations.seed = a.seed;
    }
    const sim::Scenario& s = *scenario;
    name = s.name;
    o.odometry.noise = eval::frontEndNoise(s.segmentation_noise, s.seed);
    const sim::RendererBackend backend =
        sim::parseRendererBackend(a.renderer.empty() ? "embree" : a.renderer);
    o.renderer = sim::rendererBackendName(backend);
    source = std::make_unique<sim::RenderedSequence>(s, w, h, backend);
  }
  o.odometry.surround_view = surroundViewOptions(a.surround_view, source->rig(), a.input);
  if (seed_given) o.odometry.noise.seed = a.seed;
  o.odometry.noise = withNoisePreset(o.odometry.noise, a.noise_preset);
  o.scenario_name = a.name.empty() ? name : a.name;
  o.run_name = run_name;
  o.sweep = sweep;
  if (!sweep.field.empty()) o.scenario_name = sweepFolder(sweep);
  const size_t total = std::min(o.odometry.end_frame, source->frameCount()) -
                       std::min(o.odometry.first_frame, source->frameCount());
  // The scenario from above, for the dashboard's inspection images of the fusion's run; drawn
  // first, so that a path off the scene fails before the long run, not after it.
  std::string preview_png;
  if (scenario) {
    const auto& seq = static_cast<const sim::RenderedSequence&>(*source);
    std::vector<uchar> png;
    cv::imencode(".png", sim::renderScenePreview(seq.scene(), *scenario, seq.trajectory()), png);
    preview_png.assign(png.begin(), png.end());
  }
  ProgressBar bar("frames", total);
  o.progress = [&](size_t done, size_t) { bar.update(done); };
  const std::vector<eval::ModeResult> results = eval::runExperiment(*source, o);
  bar.finish();
  for (const eval::ModeResult& r : results)
    if (r.mode == "fused" && !preview_png.empty()) {
      std::filesystem::create_directories(r.dir + "/inspect");
      writeFileAtomic(r.dir + "/inspect/scenario-preview.png", preview_png);
    }
  std::printf("%s/%s, run %s, %zu frames:\n%s", o.results_dir.c_str(), o.scenario_name.c_str(),
              o.run_name.c_str(), total, eval::formatExperimentTable(results).c_str());
  size_t missing = 0, images = 0;
  for (const eval::ModeResult& r : results) {
    missing = std::max(missing, r.missing_images);
    images = std::max(images, r.camera_images);
  }
  // A scenario's own dropouts are what it asks for, not a broken dataset.
  const bool declared = declared_dropouts || (scenario && scenario->perturbations.dropouts.active());
  if (!declared && missingImagesBeyondLimit(missing, images, a.allow_missing)) return 1;
  return 0;
}

}  // namespace

void addExperimentCommands(CLI::App& app, Action* action) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* c = app.add_subcommand(
      "experiment",
      "Run the odometry modes over a scenario (rendered on the fly) or a dataset, evaluate each against the ground "
      "truth and write a results tree for `vilivo dashboard`");
  c->add_option("INPUT", a->input, "Scenario YAML (rendered frame by frame, no images stored) or dataset folder")
      ->required();
  c->add_option("-o,--output", a->output, "Results tree (RESULTS/<scenario>/<mode>/<run>/)")->required();
  c->add_option("--modes", a->modes, "Modes to run: scan, feature, fused, odometry (default all four)")
      ->delimiter(',')
      ->check(CLI::IsMember(odometryModeNames()));
  c->add_option("--name", a->name, "Scenario folder name (default: the scenario's name)");
  c->add_option("--run", a->run, "Run folder name (default: <UTC time>-<commit>)");
  c->add_option("--commit", a->commit, "Commit recorded in run.json (default: $VILIVO_COMMIT, else 'unknown')");
  c->add_option("--segmenter", a->segmenter,
                "ground-truth, noisy (the default with label images) or onnx (the default for a recording)")
      ->check(CLI::IsMember(segmenterNames()));
  c->add_option("--model", a->model, "ONNX model for --segmenter onnx (default: the shipped one)");
  CLI::Option* seed = c->add_option(
      "--seed", a->seed,
      "The seed: for a scenario its own seed (the CAN, sensor and segmentation noise, as if the scenario said it); "
      "for a dataset the noisy segmenter's (default: the scenario's seed)");
  c->add_option("--frames", a->frames, "A:B, the frames to process (end exclusive)");
  c->add_option("--resolution", a->resolution, "Image size WxH for a scenario (the rig scaled, same aspect)");
  c->add_option("--renderer", a->renderer, "Renderer backend for a scenario: embree (default) or osmesa");
  c->add_option("--threads", a->threads, "Worker threads of the renderer (default: all cores)")->check(CLI::Range(1, 1024));
  addFusionOptions(c, &a->fusion, &a->allow_missing);
  addNoVerifyOption(c, &a->no_verify);
  addNoisePresetOption(c, &a->noise_preset);
  addSurroundViewOptions(c, &a->surround_view);
  c->add_option("--sweep", a->sweep,
                "FIELD=A:B:N: run the modes at N values of a scenario field from A to B (e.g. "
                "perturbations.camera_mount.front.yaw_deg=0:2:5), each into RESULTS/<scenario>+<field>_<value>/, "
                "for the dashboard's robustness curves (docs/robustness.md)");
  c->add_flag("--no-ransac", a->no_ransac, "Ablation: keep every correspondence");
  c->add_flag("--no-ba", a->no_ba, "Ablation: no local bundle adjustment");
  c->add_flag("--no-odometry-check", a->no_odometry_check, "Ablation: never fall back to odometry");
  c->callback([=] {
    *action = [=] {
      std::unique_ptr<tbb::global_control> threads;
      if (a->threads > 0)
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, a->threads);
      eval::ExperimentOptions o;
      o.results_dir = a->output;
      o.modes = a->modes;
      o.source = a->input;
      o.odometry.segmenter = a->segmenter.empty() ? "noisy" : a->segmenter;
      o.odometry.onnx_model = a->model;
      o.odometry.tracker.use_ransac = !a->no_ransac;
      o.odometry.tracker.use_local_ba = !a->no_ba;
      o.odometry.tracker.use_odometry_check = !a->no_odometry_check;
      o.odometry.tracker.fusion.weighting = fusionWeightingFromName(a->fusion);
      if (!a->frames.empty()) parseFrames(a->frames, &o.odometry.first_frame, &o.odometry.end_frame);
      o.commit = a->commit;
      if (o.commit.empty()) {
        const char* env = std::getenv("VILIVO_COMMIT");
        o.commit = env && *env ? env : "unknown";
      }

      requireWritableFolder(a->output);
      // The sweep's points, or the one run.
      struct Point {
        std::unique_ptr<sim::Scenario> scenario;  // null for a dataset
        eval::ExperimentOptions::SweepPoint sweep;
      };
      std::vector<Point> points;
      if (std::filesystem::is_directory(a->input)) {
        if (!a->sweep.empty()) throw InputError(a->input, "--sweep", "a scenario file (a dataset is rendered already)");
        points.emplace_back();
      } else {
        auto base = std::make_unique<sim::Scenario>(sim::loadScenario(a->input));
        if (a->sweep.empty()) {
          points.push_back({std::move(base), {}});
        } else {
          std::string field;
          std::vector<double> values;
          parseSweep(a->sweep, &field, &values);
          for (double v : values)
            points.push_back({std::make_unique<sim::Scenario>(sim::withScenarioField(*base, field, v)),
                              {a->name.empty() ? base->name : a->name, field, v}});
        }
      }
      std::string run_name = a->run;
      if (run_name.empty()) {
        std::string t = eval::utcTimeNow();
        t.erase(std::remove_if(t.begin(), t.end(), [](char ch) { return ch == '-' || ch == ':'; }), t.end());
        run_name = t + "-" + o.commit.substr(0, 8);
      }
      int status = 0;
      for (Point& point : points) {
        if (points.size() > 1)
          std::printf("%s = %g:\n", point.sweep.field.c_str(), point.sweep.value);
        const int rc = runPoint(*a, o, seed->count() > 0, std::move(point.scenario), point.sweep, run_name);
        status = std::max(status, rc);
      }
      return status;
    };
  });
}

}  // namespace vilivo::cli
