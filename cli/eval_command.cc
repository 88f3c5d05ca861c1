// vilivo eval | dashboard: Relative Error and ATE of a TUM trajectory, the regression check, and
// the static HTML accuracy report over a results tree (docs/eval-metrics.md, docs/dashboard.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "eval/dashboard.h"
#include "eval/evaluation.h"
#include "vilivo/core/rig.h"
#include "eval/alignment.h"
#include "eval/association.h"
#include "eval/metrics_json.h"
#include "eval/regression.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/path_policy.h"
#include "vilivo/core/tum.h"

namespace vilivo::cli {

namespace {

void printStats(const char* name, const eval::ErrorStatistics& s) {
  if (s.num_samples == 0) {
    std::printf("  %-16s no samples\n", name);
    return;
  }
  std::printf("  %-16s rmse %-10.4g mean %-10.4g median %-10.4g std %-10.4g max %-10.4g n %zu\n",
              name, s.rmse, s.mean, s.median, s.std, s.max, s.num_samples);
}

void printResult(const eval::EvalResult& r) {
  std::printf("%zu of %zu estimated poses matched %zu ground-truth poses; ground truth %.2f m long\n",
              r.matches.size(), r.num_est, r.num_gt, r.gt_length);
  std::printf("alignment %s on %d poses, scale %.6g\n", eval::toString(r.options.alignment).c_str(),
              r.alignment.frames_used, r.alignment.alignment.scale);
  std::printf("ATE\n");
  printStats("trans (m)", r.ate_trans);
  printStats("rot (deg)", r.ate_rot);
  for (const eval::RelativeErrorAtLength& l : r.relative_errors) {
    std::printf("RE %s (%.2f m, %zu segments)\n", l.label.c_str(), l.samples.length, l.samples.size());
    printStats("trans (%)", l.trans_perc);
    printStats("rot (deg)", l.rot_deg);
    printStats("rot (deg/m)", l.rot_deg_per_m);
  }
  for (const std::string& w : r.warnings) std::printf("warning: %s\n", w.c_str());
}

struct BaselineArgs {
  std::string file;
  std::string entry;
  std::vector<std::string> metrics;
  double tolerance = -1.0;
  double tolerance_abs = -1.0;
};

void addBaselineOptions(CLI::App* cmd, BaselineArgs& b) {
  cmd->add_option("--baseline", b.file,
                  "Baseline file (vilivo-baseline/1) or a metrics.json of an earlier run; exits 1 "
                  "when a metric regressed");
  cmd->add_option("--tolerance", b.tolerance,
                  "Relative tolerance: regressed when value > baseline * (1 + tolerance) + "
                  "tolerance-abs (default: the baseline file's, else 0.1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tolerance-abs", b.tolerance_abs, "Absolute tolerance added to the limit")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--metric", b.metrics,
                  "Metric to compare when the baseline is a metrics file (repeatable; default the "
                  "summary.* ATE and RE metrics)");
}

eval::Baseline loadBaselineArgs(const BaselineArgs& a) {
  eval::Baseline b = eval::loadBaseline(a.file, a.metrics);
  if (a.tolerance >= 0) b.tolerance.relative = a.tolerance;
  if (a.tolerance_abs >= 0) b.tolerance.absolute = a.tolerance_abs;
  return b;
}

// The JSON pointer of the first number that is not finite (nlohmann keeps them as doubles and
// writes them as null), or "".
std::string firstNonFinite(const nlohmann::json& j, const std::string& at) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : (at.empty() ? "/" : at);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string found = firstNonFinite(it.value(), at + "/" + it.key());
      if (!found.empty()) return found;
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string found = firstNonFinite(j[i], at + "/" + std::to_string(i));
      if (!found.empty()) return found;
    }
  }
  return "";
}

}  // namespace

// A scale-free estimator's scale drift: sim3 fitted on the first and on the last third of the
// matched poses alone.
void printScaleDrift(const Trajectory& gt, const Trajectory& est, const eval::EvalOptions& o) {
  const std::vector<eval::Match> m = eval::associate(est, gt, o.max_time_difference, o.time_offset);
  const size_t third = m.size() / 3;
  if (third < 3) return;
  double scale[2] = {0.0, 0.0};
  for (int part = 0; part < 2; ++part) {
    std::vector<Eigen::Isometry3d> e, g;
    for (size_t k = part == 0 ? 0 : m.size() - third; k < (part == 0 ? third : m.size()); ++k) {
      e.push_back(est[m[k].est].T_W_B);
      g.push_back(gt[m[k].gt].T_W_B);
    }
    try {
      scale[part] = eval::alignTrajectory(e, g, eval::AlignmentType::kSim3, -1).alignment.scale;
    } catch (const InputError&) {
      return;  // a third that does not spread: no scale to say
    }
  }
  std::printf("scale drift: sim3 scale %.4f on the first third of the poses, %.4f on the last (ratio %.3f)\n",
              scale[0], scale[1], scale[1] / scale[0]);
}

void addEvalCommands(CLI::App& app, Action* action) {
  struct EvalArgs {
    std::string gt, est, output;
    std::string align = "se3";
    int align_frames = -1;
    std::vector<double> lengths, percents;
    double max_time_diff = eval::kDefaultMaxTimeDifference;
    double offset = 0.0;
    bool no_samples = false;
    std::string est_frame = "body", rig, camera;
    BaselineArgs baseline;
  };
  auto a = std::make_shared<EvalArgs>();
  CLI::App* ev = app.add_subcommand(
      "eval", "Relative Error and ATE of an estimated TUM trajectory against ground truth "
              "(rpg_trajectory_evaluation definitions); exit 0 ok, 1 regression, 2 bad input");
  ev->add_option("--gt", a->gt, "Ground-truth TUM trajectory")->required();
  ev->add_option("--est", a->est, "Estimated TUM trajectory")->required();
  ev->add_option("--align", a->align, "Alignment: se3, sim3, posyaw or none")
      ->check(CLI::IsMember({"se3", "sim3", "posyaw", "none"}));
  ev->add_option("--align-frames", a->align_frames, "Align on the first N matched poses (-1: all)");
  auto* lengths = ev->add_option("--lengths", a->lengths, "RE segment lengths in metres, e.g. 5,10,20")
                      ->delimiter(',');
  auto* percents = ev->add_option("--percent", a->percents,
                                  "RE segment lengths in percent of the ground-truth length "
                                  "(default 10,20,30,40,50)")
                       ->delimiter(',');
  lengths->excludes(percents);
  ev->add_option("--max-time-diff", a->max_time_diff, "Association window in seconds (default 0.02)");
  ev->add_option("--offset", a->offset, "Time offset added to the ground-truth stamps (s)");
  ev->add_option("--est-frame", a->est_frame,
                 "What the estimate's poses are of: body (the vehicle, T_W_B: default) or camera (a camera-only "
                 "estimator's T_W_C: the ground truth is moved to --camera of --rig, T_W_B T_B_C)")
      ->check(CLI::IsMember({"body", "camera"}));
  ev->add_option("--rig", a->rig, "With --est-frame camera: the rig file (a dataset's calibration/rig.yaml)");
  ev->add_option("--camera", a->camera, "With --est-frame camera: the camera's name in the rig");
  ev->add_option("-o,--output", a->output, "Metrics JSON to write (docs/eval-metrics.md)");
  ev->add_flag("--no-samples", a->no_samples, "Leave the per-pose and per-segment samples out of the JSON");
  addBaselineOptions(ev, a->baseline);
  ev->callback([=] {
    *action = [=] {
      eval::EvalOptions o;
      o.alignment = eval::parseAlignmentType(a->align);
      o.align_frames = a->align_frames;
      o.lengths = a->lengths;
      if (!a->percents.empty()) o.percents = a->percents;
      o.max_time_difference = a->max_time_diff;
      o.time_offset = a->offset;
      o.gt_name = a->gt;
      o.est_name = a->est;
      // The metrics must not replace an input.
      if (!a->output.empty())
        for (const std::string* in : {&a->gt, &a->est, &a->baseline.file})
          if (!in->empty() && isSameFile(a->output, *in))
            throw InputError(a->output, "-o", "a file other than the inputs (--gt, --est, --baseline)",
                             "the same file as " + *in);
      // Read the baseline first: a bad baseline path fails before the work.
      std::unique_ptr<eval::Baseline> baseline;
      if (!a->baseline.file.empty())
        baseline = std::make_unique<eval::Baseline>(loadBaselineArgs(a->baseline));
      Trajectory gt = readTum(a->gt);
      const Trajectory est = readTum(a->est);
      if (a->est_frame == "camera") {
        if (a->rig.empty() || a->camera.empty())
          throw InputError("", "--est-frame camera", "--rig RIG and --camera NAME (whose poses the estimate holds)");
        const Rig rig = loadRig(a->rig);
        const RigCamera* cam = rig.find(a->camera);
        if (!cam) throw InputError(a->rig, "--camera", "a camera of the rig", "'" + a->camera + "'");
        for (auto& p : gt) p.T_W_B = p.T_W_B * cam->T_B_C;
        std::printf("ground truth moved to camera %s (T_W_B T_B_C): the metrics compare camera trajectories\n",
                    a->camera.c_str());
      } else if (!a->rig.empty() || !a->camera.empty()) {
        throw InputError("", "--rig/--camera", "--est-frame camera with them");
      }
      const eval::EvalResult r = eval::evaluate(gt, est, o);
      printResult(r);
      if (o.alignment == eval::AlignmentType::kSim3) printScaleDrift(gt, est, o);
      eval::MetricsJsonOptions jo;
      jo.samples = !a->no_samples;
      const nlohmann::json j = eval::metricsToJson(r, jo);
      // A finite input can still overflow (a position of 1e300): no metric may be other than finite.
      const std::string bad_metric = firstNonFinite(j, "");
      if (!bad_metric.empty())
        throw InputError(a->est, "", "a trajectory whose metrics are finite (positions within physical limits)",
                         "a non-finite value at " + bad_metric);
      if (!a->output.empty()) {
        writeFileAtomic(a->output, j.dump(1) + "\n");
        std::printf("wrote %s\n", a->output.c_str());
      }
      if (!baseline) return 0;
      std::string entry = a->baseline.entry;
      if (entry.empty() && baseline->entries.size() == 1) entry = baseline->entries.begin()->first;
      if (!baseline->entries.count(entry))
        throw InputError(a->baseline.file, "entries", "an entry named by --baseline-entry",
                         entry.empty() ? "several entries and no --baseline-entry" : "'" + entry + "'");
      const auto checks = eval::checkAgainstBaseline(*baseline, entry, eval::flattenMetrics(j));
      std::printf("%s", eval::formatChecks(checks).c_str());
      const bool bad = eval::anyRegression(checks);
      std::printf("%s\n", bad ? "REGRESSION against the baseline" : "no regression against the baseline");
      return bad ? 1 : 0;
    };
  });
  ev->add_option("--baseline-entry", a->baseline.entry,
                 "Entry of the baseline file to compare with (\"scenario/mode\"); needed when it "
                 "has several");

  struct DashArgs {
    std::string results, output = "dashboard.html", write_baseline;
    bool no_plots = false;
    std::string python = "/usr/bin/python3", plots_script;
    std::string title = "ViLiVO accuracy dashboard", figures;
    BaselineArgs baseline;
  };
  auto d = std::make_shared<DashArgs>();
  CLI::App* dash = app.add_subcommand(
      "dashboard", "Static HTML accuracy report over a results tree (scenario/mode/run); with "
                   "--baseline exits 1 when a metric regressed");
  dash->add_option("RESULTS", d->results, "Results tree (docs/dashboard.md)")->required();
  dash->add_option("-o,--output", d->output, "HTML file to write (default dashboard.html)");
  dash->add_option("--write-baseline", d->write_baseline,
                   "Also write a baseline file from the latest run of each scenario/mode");
  dash->add_flag("--no-plots", d->no_plots, "Skip the matplotlib plots");
  dash->add_option("--python", d->python, "Python with matplotlib (default /usr/bin/python3)");
  dash->add_option("--plots-script", d->plots_script, "Plotting script (default eval/plots.py)");
  dash->add_option("--title", d->title, "Page title");
  dash->add_option("--figures", d->figures, "Also keep every plot in this folder as <id>.png (for documents)");
  addBaselineOptions(dash, d->baseline);
  dash->callback([=] {
    *action = [=] {
      std::unique_ptr<eval::Baseline> baseline;
      if (!d->baseline.file.empty())
        baseline = std::make_unique<eval::Baseline>(loadBaselineArgs(d->baseline));
      const eval::ResultsTree tree = eval::scanResults(d->results);
      eval::DashboardOptions o;
      o.output = d->output;
      o.baseline = baseline.get();
      o.plots = !d->no_plots;
      o.python = d->python;
      o.plots_script = d->plots_script;
      o.title = d->title;
      o.figures_dir = d->figures;
      const eval::DashboardSummary s = eval::writeDashboard(tree, o);
      for (const std::string& w : s.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
      std::printf("wrote %s: %d rows, %d images, %zu runs\n", d->output.c_str(), s.rows, s.images,
                  tree.runs.size());
      if (!d->write_baseline.empty()) {
        eval::Tolerance tol;
        if (d->baseline.tolerance >= 0) tol.relative = d->baseline.tolerance;
        if (d->baseline.tolerance_abs >= 0) tol.absolute = d->baseline.tolerance_abs;
        writeFileAtomic(d->write_baseline,
                        eval::baselineToJson(eval::baselineFromResults(tree, tol)).dump(1) + "\n");
        std::printf("wrote baseline %s\n", d->write_baseline.c_str());
      }
      if (!baseline) return 0;
      std::printf("%s", eval::formatChecks(s.checks).c_str());
      std::printf("%s\n", s.regression ? "REGRESSION against the baseline" : "no regression against the baseline");
      return s.regression ? 1 : 0;
    };
  });
}

}  // namespace vilivo::cli
