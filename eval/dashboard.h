// The accuracy dashboard: reads a results tree (scenario / mode / run, each run stamped with a
// commit and a time; layout in docs/dashboard.md) and writes one self-contained static HTML page:
// a table of ATE and RE per scenario and mode (the latest run of each) with pass/fail against a
// baseline, trend plots across runs, top-down trajectories, RE box plots, error over time and the
// front end's inspection images. Images are embedded as base64 data URIs: the page needs no
// network and no companion files. Plots come from eval/plots.py (matplotlib); without Python the
// page is still written, stating that the plots are missing.
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/regression.h"

namespace vilivo::eval {

struct RunRecord {
  std::string scenario, mode, run_id;  // the three directory names
  std::string commit = "unknown", time;  // from run.json
  std::string segmenter;                  // from run.json, when it says
  double segmentation_iou = -1.0;         // run.json's segmentation_iou_mean; -1: not given
  std::filesystem::path dir;
  bool has_metrics = false;
  bool metrics_computed = false;  // evaluated here from the TUM files (no metrics.json)
  nlohmann::json metrics;
  MetricValues values;
  std::string groundtruth, trajectory;        // groundtruth.tum / trajectory.tum, when present
  std::vector<std::string> inspection_images;  // inspect/*.png|*.jpg, sorted
  // run.json's "sweep" (`vilivo experiment --sweep`): the scenario swept, the field and its value
  // at this point; empty field when the run is no sweep's.
  std::string sweep_scenario, sweep_field;
  double sweep_value = 0.0;
  double frames = 0, fallbacks = 0;  // run.json's frames and odometry_fallbacks (0 when absent)
  std::string entry() const { return scenario + "/" + mode; }
};

// The seeds of one configuration: runs of a scenario/mode whose names differ only in a trailing
// ".s<seed>" (as the workflow names them, docs/workflow.md). The group's name is the run id
// without it; a run without such a suffix is a group of its own.
std::string seedGroupOf(const std::string& run_id);

struct RunGroup {
  std::string name;                       // seedGroupOf() of its runs
  const RunRecord* latest = nullptr;      // the newest member
  std::vector<const RunRecord*> members;  // every run of the group (with or without metrics)
  MetricValues values;                    // the means over the members with metrics
  MetricSpreads spreads;                  // the same with their spread, where >= 2 seeds have it
  size_t seeds() const { return members.size(); }
};

struct ResultsTree {
  std::vector<RunRecord> runs;  // sorted by scenario, mode, time, run id
  std::vector<std::string> warnings;
  // The latest run of each scenario/mode, in table order.
  std::vector<const RunRecord*> latest() const;
  // The group of each scenario/mode's latest run, in table order.
  std::vector<RunGroup> latestGroups() const;
  // Every group of one scenario/mode, oldest first (by its newest member).
  std::vector<RunGroup> groups(const std::string& entry) const;
};

// Scans `root`. Throws InputError when it is not a folder or a run.json / metrics.json is
// malformed; a run folder without metrics is listed (and is a failure against a baseline).
ResultsTree scanResults(const std::string& root);

// A baseline from the latest run of each scenario/mode: the given metrics (default:
// defaultRegressionMetrics()) with the given default tolerance; from the means and spreads of its
// seeds where the latest run is one of a seed group.
Baseline baselineFromResults(const ResultsTree& tree, const Tolerance& tolerance,
                             const std::vector<std::string>& metrics = {});

struct DashboardOptions {
  std::string output;              // the HTML file to write
  const Baseline* baseline = nullptr;
  bool plots = true;
  std::string python = "/usr/bin/python3";
  std::string plots_script;        // default: $VILIVO_PLOTS_PY, else the source tree's eval/plots.py
  std::string title = "ViLiVO accuracy dashboard";
  std::string figures_dir;         // also keep every plot there as <id>.png ("" : only embedded)
};

struct DashboardSummary {
  int rows = 0;
  int images = 0;
  std::vector<MetricCheck> checks;
  bool regression = false;
  std::vector<std::string> warnings;
};

DashboardSummary writeDashboard(const ResultsTree& tree, const DashboardOptions& options);

// The sweeps of a results tree: each swept scenario and field with, per mode and value, the
// latest run's seed group (the mean over its seeds, as the table shows it).
struct SweepCell {
  double re = std::nan(""), rot = std::nan("");  // RE translation (%) and rotation (deg/m) means
  double re_ci95 = std::nan("");                  // the RE mean's 95 % half-width (>= 2 seeds)
  double fallback = std::nan("");                 // share of frames on the odometry
  size_t seeds = 0;                               // 0: no run at this value
};
struct Sweep {
  std::string scenario, field;
  std::vector<double> values;                           // sorted
  std::map<std::string, std::vector<SweepCell>> cells;  // mode -> one cell per value
};
std::vector<Sweep> sweepsOf(const ResultsTree& tree);

// The default plotting script.
std::string defaultPlotsScript();

}  // namespace vilivo::eval
