// vilivo run | scan-match: the odometry on a dataset, and the scan matcher on two CSM scans.
#include <cstdio>
#include <iostream>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "vilivo/frontend/segmenters.h"
#include "eval/experiment/scenario_noise.h"
#include "eval/statistics.h"
#include "vilivo/backend/scan_matcher.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/progress.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/frontend/laser_scan.h"
#include "vilivo/pipeline/odometry_pipeline.h"

namespace vilivo::cli {


void addRunCommands(CLI::App& app, Action* action) {
  struct RunArgs {
    std::string dataset, output, mode = "fused", segmenter, frames, model, noise_preset;
    bool no_ransac = false, no_ba = false, no_odometry_check = false;
    std::string fusion = "information";
    bool allow_missing = false;
    bool no_verify = false;
    uint64_t seed = 0;
    SurroundViewChoice surround_view;
  };
  auto a = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run", "Run ViLiVO on a dataset: trajectory.tum, keyframes.tum, diagnostics.csv");
  run->add_option("DATASET", a->dataset, "Dataset folder (docs/dataset-format.md)")->required();
  run->add_option("--mode", a->mode, "scan, feature, fused, or odometry (CAN dead reckoning alone)")
      ->check(CLI::IsMember(odometryModeNames()));
  run->add_option("--segmenter", a->segmenter,
                  "ground-truth, noisy (the default with label images) or onnx (the default without: a recording)")
      ->check(CLI::IsMember(segmenterNames()));
  run->add_option("--model", a->model, "ONNX model for --segmenter onnx (default: the shipped one)");
  CLI::Option* seed = run->add_option(
      "--seed", a->seed, "Seed of the noisy segmenter (default: the dataset's scenario seed)");
  run->add_option("--frames", a->frames, "A:B, the frames to process (end exclusive)");
  addFusionOptions(run, &a->fusion, &a->allow_missing);
  addNoVerifyOption(run, &a->no_verify);
  addNoisePresetOption(run, &a->noise_preset);
  addSurroundViewOptions(run, &a->surround_view);
  run->add_flag("--no-ransac", a->no_ransac, "Ablation: keep every correspondence");
  run->add_flag("--no-ba", a->no_ba, "Ablation: no local bundle adjustment");
  run->add_flag("--no-odometry-check", a->no_odometry_check, "Ablation: never fall back to odometry");
  run->add_option("-o,--output", a->output, "Output folder")->required();
  run->callback([=] {
    *action = [=] {
      OdometryOptions o;
      o.tracker.use_ransac = !a->no_ransac;
      o.tracker.use_local_ba = !a->no_ba;
      o.tracker.use_odometry_check = !a->no_odometry_check;
      o.tracker.fusion.weighting = fusionWeightingFromName(a->fusion);
      o.onnx_model = a->model;
      o.noise = eval::datasetNoise(a->dataset, o.noise);
      if (seed->count() > 0) o.noise.seed = a->seed;
      o.noise = withNoisePreset(o.noise, a->noise_preset);
      if (!a->frames.empty()) parseFrames(a->frames, &o.first_frame, &o.end_frame);
      requireWritableFolder(a->output);
      const DatasetReader dataset(a->dataset, /*allow_incomplete=*/false, /*verify=*/!a->no_verify);
      o.segmenter = segmenterForDataset(a->segmenter, dataset.hasLabels(), "noisy", a->dataset);
      o.surround_view = surroundViewOptions(a->surround_view, dataset.rig(), a->dataset + "/calibration/rig.yaml");
      const size_t total = std::min(o.end_frame, dataset.frameCount()) - std::min(o.first_frame, dataset.frameCount());
      ProgressBar bar("frames", total);
      const OdometryRun r =
          std::move(runOdometryModes(dataset, o, {a->mode}, [&](size_t done, size_t) { bar.update(done); }).front());
      bar.finish();
      writeOdometryRun(a->output, r);
      size_t fallbacks = 0, missing = 0;
      for (const auto& f : r.frames) {
        fallbacks += f.tracker.fallback != Fallback::kNone;
        missing += static_cast<size_t>(f.missing_images);
      }
      const size_t images = r.frames.size() * dataset.rig().cameras.size();
      std::printf("%s: %zu poses, %zu keyframes, %zu odometry fallbacks (mode %s, segmenter %s)\n",
                  a->output.c_str(), r.trajectory.size(), r.keyframes.size(), fallbacks,
                  a->mode.c_str(), o.segmenter.c_str());
      if (!r.frames.empty()) {
        std::vector<double> total, read;
        for (const PipelineFrame& f : r.frames) {
          total.push_back(f.t_total_ms);
          read.push_back(f.t_read_ms);
        }
        std::printf("odometry %.2f ms a frame (median; p99 %.2f), reading the images %.2f ms (diagnostics.csv has each stage)\n",
                    eval::computeStatistics(total).median, eval::percentile(total, 0.99),
                    eval::computeStatistics(read).median);
      }
      // A dataset's declared dropouts are its scenario's, not damage.
      if (dataset.droppedImages() == 0 && missingImagesBeyondLimit(missing, images, a->allow_missing)) return 1;
      return 0;
    };
  });

  struct MatchArgs {
    std::string ref, sens;
    std::vector<double> guess{0, 0, 0};
    std::vector<double> guess_sigma;
    bool no_restart = false;
  };
  auto m = std::make_shared<MatchArgs>();
  CLI::App* sm = app.add_subcommand(
      "scan-match", "PL-ICP on two scans in CSM's JSON format; prints one JSON line like CSM's sm1");
  sm->add_option("REF", m->ref, "Reference scan (CSM laser_data JSON)")->required();
  sm->add_option("SENS", m->sens, "Sensor scan (CSM laser_data JSON)")->required();
  sm->add_option("--guess", m->guess, "First guess x y theta of SENS in REF")->expected(3);
  sm->add_option("--guess-sigma", m->guess_sigma,
                 "The guess as a prior with these standard deviations sx sy (m) stheta (rad)")
      ->expected(3)
      ->check(CLI::PositiveNumber);
  sm->add_flag("--no-restart", m->no_restart, "Turn off CSM's restart rule");
  sm->callback([=] {
    *action = [=] {
      const LaserScan ref = fromCsmJson(readFile(m->ref), m->ref);
      const LaserScan sens = fromCsmJson(readFile(m->sens), m->sens);
      ScanMatcherParams p;
      p.restart = !m->no_restart;
      if (!m->guess_sigma.empty()) p.guess_sigma = Eigen::Vector3d(m->guess_sigma[0], m->guess_sigma[1], m->guess_sigma[2]);
      const ScanMatchResult r =
          ScanMatcher(p).match(ref, sens, SE2(m->guess[0], m->guess[1], m->guess[2]));
      const Eigen::Matrix3d& c = r.covariance;
      std::printf("{\"x\": [%.9g, %.9g, %.9g], \"valid\": %d, \"iterations\": %d, \"nvalid\": %d, "
                  "\"error\": %.9g, \"degenerate\": %d, \"information_ratio\": %.6g, "
                  "\"cov_x\": [[%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g]]}\n",
                  r.T_ref_sens.x(), r.T_ref_sens.y(), r.T_ref_sens.theta(), r.valid ? 1 : 0,
                  r.iterations, r.nvalid, r.error, r.degenerate ? 1 : 0, r.information_ratio,
                  c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2));
      return r.valid ? 0 : 1;
    };
  });
}

}  // namespace vilivo::cli
