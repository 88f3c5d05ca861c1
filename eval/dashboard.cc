#include "eval/dashboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "eval/evaluation.h"
#include "eval/metrics_json.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/tum.h"

namespace vilivo::eval {

namespace fs = std::filesystem;
using nlohmann::json;

#ifndef VILIVO_EVAL_PLOTS_PY
#define VILIVO_EVAL_PLOTS_PY "eval/plots.py"
#endif

std::string defaultPlotsScript() {
  if (const char* env = std::getenv("VILIVO_PLOTS_PY"); env && *env) return env;
  return VILIVO_EVAL_PLOTS_PY;
}

namespace {

std::vector<fs::path> subdirs(const fs::path& p) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_directory() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

json readJson(const fs::path& p) {
  try {
    return json::parse(readFile(p.string()));
  } catch (const json::exception& e) {  // parse errors, and numbers beyond a double
    throw InputError(p.string(), "", "JSON", std::string("a parse error: ") + e.what());
  }
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += k[v >> 6 & 63];
    out += k[v & 63];
  }
  if (i < in.size()) {
    unsigned v = (unsigned char)in[i] << 16;
    if (i + 1 < in.size()) v |= (unsigned char)in[i + 1] << 8;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += i + 1 < in.size() ? k[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string dataUri(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const char* mime = ext == ".png" ? "image/png" : ext == ".svg" ? "image/svg+xml" : "image/jpeg";
  return std::string("data:") + mime + ";base64," + base64(readFile(p.string()));
}

std::string fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "&ndash;";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum((unsigned char)c) ? c : '_';
  return o;
}

// The table's columns: a metric name and its heading.
const std::vector<std::pair<std::string, std::string>>& tableColumns() {
  static const std::vector<std::pair<std::string, std::string>> k = {
      {"summary.ate_trans_m_rmse", "ATE trans RMSE (m)"},
      {"summary.ate_rot_deg_rmse", "ATE rot RMSE (deg)"},
      {"summary.re_trans_perc_mean", "RE trans mean (%)"},
      {"summary.re_rot_deg_per_m_mean", "RE rot mean (deg/m)"},
  };
  return k;
}

}  // namespace

std::vector<const RunRecord*> ResultsTree::latest() const {
  std::vector<const RunRecord*> out;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (i + 1 == runs.size() || runs[i + 1].entry() != runs[i].entry()) out.push_back(&runs[i]);
  return out;
}

std::string seedGroupOf(const std::string& run_id) {
  const size_t dot = run_id.rfind(".s");
  if (dot == std::string::npos || dot == 0 || dot + 2 == run_id.size()) return run_id;
  for (size_t i = dot + 2; i < run_id.size(); ++i)
    if (run_id[i] < '0' || run_id[i] > '9') return run_id;
  return run_id.substr(0, dot);
}

namespace {

RunGroup makeGroup(std::vector<const RunRecord*> members) {
  RunGroup g;
  g.name = seedGroupOf(members.front()->run_id);
  g.members = std::move(members);
  g.latest = g.members.front();
  for (const RunRecord* r : g.members)
    if (std::tie(r->time, r->run_id) > std::tie(g.latest->time, g.latest->run_id)) g.latest = r;
  std::map<std::string, std::vector<double>> by_metric;
  for (const RunRecord* r : g.members)
    for (const auto& [k, v] : r->values) by_metric[k].push_back(v);
  for (const auto& [k, vs] : by_metric) {
    const Spread sp = spreadOf(vs);
    g.values[k] = sp.mean;
    if (sp.n >= 2) g.spreads[k] = sp;
  }
  return g;
}

}  // namespace

std::vector<RunGroup> ResultsTree::groups(const std::string& entry) const {
  std::map<std::string, std::vector<const RunRecord*>> by_name;
  for (const RunRecord& r : runs)
    if (r.entry() == entry) by_name[seedGroupOf(r.run_id)].push_back(&r);
  std::vector<RunGroup> out;
  for (auto& [name, members] : by_name) out.push_back(makeGroup(members));
  std::sort(out.begin(), out.end(), [](const RunGroup& a, const RunGroup& b) {
    return std::tie(a.latest->time, a.latest->run_id) < std::tie(b.latest->time, b.latest->run_id);
  });
  return out;
}

std::vector<RunGroup> ResultsTree::latestGroups() const {
  std::vector<RunGroup> out;
  for (const RunRecord* r : latest())
    for (RunGroup& g : groups(r->entry()))
      if (g.name == seedGroupOf(r->run_id)) out.push_back(std::move(g));
  return out;
}

ResultsTree scanResults(const std::string& root) {
  if (!fs::is_directory(root))
    throw InputError(root, "results", "a folder holding scenario/mode/run folders", "not a folder");
  ResultsTree tree;
  for (const fs::path& scenario : subdirs(root)) {
    for (const fs::path& mode : subdirs(scenario)) {
      for (const fs::path& run : subdirs(mode)) {
        RunRecord r;
        r.scenario = scenario.filename().string();
        r.mode = mode.filename().string();
        r.run_id = run.filename().string();
        r.dir = run;
        const fs::path run_json = run / "run.json";
        if (fs::exists(run_json)) {
          const json j = readJson(run_json);
          if (!j.is_object()) throw InputError(run_json.string(), "", "a JSON object");
          for (const char* key : {"commit", "time"}) {
            if (!j.contains(key) || !j[key].is_string())
              throw InputError(run_json.string(), key, "a string");
          }
          r.commit = j["commit"].get<std::string>();
          r.time = j["time"].get<std::string>();
          if (j.contains("segmenter")) {
            if (!j["segmenter"].is_string()) throw InputError(run_json.string(), "segmenter", "a string");
            r.segmenter = j["segmenter"].get<std::string>();
          }
          if (j.contains("sweep")) {
            const json& sw = j["sweep"];
            if (!sw.is_object() || !sw.contains("scenario") || !sw["scenario"].is_string() || !sw.contains("field") ||
                !sw["field"].is_string() || !sw.contains("value") || !sw["value"].is_number())
              throw InputError(run_json.string(), "sweep", "an object of scenario, field (strings) and value (a number)",
                               sw.dump());
            r.sweep_scenario = sw["scenario"].get<std::string>();
            r.sweep_field = sw["field"].get<std::string>();
            r.sweep_value = sw["value"].get<double>();
          }
          for (const auto& [key, into] : {std::pair<const char*, double*>{"frames", &r.frames},
                                          {"odometry_fallbacks", &r.fallbacks}}) {
            if (!j.contains(key)) continue;
            if (!j[key].is_number()) throw InputError(run_json.string(), key, "a number", j[key].dump());
            *into = j[key].get<double>();
          }
          if (j.contains("segmentation_iou_mean")) {
            if (!j["segmentation_iou_mean"].is_number())
              throw InputError(run_json.string(), "segmentation_iou_mean", "a number");
            r.segmentation_iou = j["segmentation_iou_mean"].get<double>();
          }
        } else {
          tree.warnings.push_back(run.string() + ": no run.json (commit and time unknown)");
        }
        if (fs::exists(run / "groundtruth.tum")) r.groundtruth = (run / "groundtruth.tum").string();
        if (fs::exists(run / "trajectory.tum")) r.trajectory = (run / "trajectory.tum").string();
        const fs::path metrics = run / "metrics.json";
        if (fs::exists(metrics)) {
          r.metrics = readMetricsJson(metrics.string());
          r.has_metrics = true;
        } else if (!r.groundtruth.empty() && !r.trajectory.empty()) {
          EvalOptions o;
          o.gt_name = r.groundtruth;
          o.est_name = r.trajectory;
          try {
            r.metrics = metricsToJson(evaluate(readTum(r.groundtruth), readTum(r.trajectory), o));
            r.has_metrics = r.metrics_computed = true;
          } catch (const InputError& e) {
            tree.warnings.push_back(run.string() + ": cannot evaluate: " + e.what());
          }
        } else {
          tree.warnings.push_back(run.string() + ": no metrics.json and no groundtruth.tum + trajectory.tum");
        }
        if (r.has_metrics) {
          r.values = flattenMetrics(r.metrics);
          for (const auto& w : r.metrics.value("warnings", json::array()))
            tree.warnings.push_back(r.entry() + "/" + r.run_id + ": " + w.get<std::string>());
        }
        const fs::path inspect = run / "inspect";
        if (fs::is_directory(inspect)) {
          for (const auto& e : fs::directory_iterator(inspect)) {
            std::string ext = e.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
            if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg"))
              r.inspection_images.push_back(e.path().string());
          }
          std::sort(r.inspection_images.begin(), r.inspection_images.end());
        }
        tree.runs.push_back(std::move(r));
      }
    }
  }
  std::sort(tree.runs.begin(), tree.runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.scenario, a.mode, a.time, a.run_id) < std::tie(b.scenario, b.mode, b.time, b.run_id);
  });
  return tree;
}

Baseline baselineFromResults(const ResultsTree& tree, const Tolerance& tolerance,
                             const std::vector<std::string>& metrics) {
  Baseline b;
  b.tolerance = tolerance;
  for (const RunGroup& g : tree.latestGroups()) {
    if (g.values.empty()) continue;
    const std::string entry = g.latest->entry();
    MetricValues& e = b.entries[entry];
    for (const std::string& k : metrics.empty() ? defaultRegressionMetrics() : metrics) {
      const auto it = g.values.find(k);
      if (it == g.values.end()) continue;
      e[k] = it->second;
      if (const auto sp = g.spreads.find(k); sp != g.spreads.end()) b.spreads[entry][k] = sp->second;
    }
  }
  return b;
}

std::vector<Sweep> sweepsOf(const ResultsTree& tree) {
  const std::vector<RunGroup> groups = tree.latestGroups();
  std::map<std::pair<std::string, std::string>, Sweep> by_key;
  for (const RunGroup& g : groups) {
    if (g.latest->sweep_field.empty()) continue;
    Sweep& s = by_key[{g.latest->sweep_scenario, g.latest->sweep_field}];
    s.scenario = g.latest->sweep_scenario;
    s.field = g.latest->sweep_field;
    s.values.push_back(g.latest->sweep_value);
  }
  std::vector<Sweep> out;
  for (auto& [key, s] : by_key) {
    std::sort(s.values.begin(), s.values.end());
    s.values.erase(std::unique(s.values.begin(), s.values.end()), s.values.end());
    for (const RunGroup& g : groups) {
      const RunRecord& r = *g.latest;
      if (r.sweep_scenario != s.scenario || r.sweep_field != s.field) continue;
      std::vector<SweepCell>& cells = s.cells[r.mode];
      cells.resize(s.values.size());
      SweepCell& c = cells[std::lower_bound(s.values.begin(), s.values.end(), r.sweep_value) - s.values.begin()];
      if (const auto it = g.values.find("summary.re_trans_perc_mean"); it != g.values.end()) c.re = it->second;
      if (const auto it = g.values.find("summary.re_rot_deg_per_m_mean"); it != g.values.end()) c.rot = it->second;
      if (const auto it = g.spreads.find("summary.re_trans_perc_mean"); it != g.spreads.end())
        c.re_ci95 = it->second.ci95Half();
      double fallback = 0.0;
      size_t counted = 0;
      for (const RunRecord* m : g.members)
        if (m->frames > 0) {
          fallback += m->fallbacks / m->frames;
          ++counted;
        }
      if (counted > 0) c.fallback = fallback / counted;
      c.seeds = g.seeds();
    }
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

std::string sweepId(const Sweep& s) { return "robust_" + slug(s.scenario + "_" + s.field); }

json orNull(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

// Writes the plot spec, runs plots.py, returns the produced images by id (missing ones absent).
std::map<std::string, fs::path> makePlots(const ResultsTree& tree, const DashboardOptions& o,
                                          const fs::path& work, std::vector<std::string>& warnings) {
  std::map<std::string, fs::path> out;
  json figures = json::array();
  std::map<std::string, std::vector<const RunRecord*>> by_scenario;
  for (const RunRecord* r : tree.latest()) by_scenario[r->scenario].push_back(r);
  std::set<std::string> ids;
  for (const auto& [scenario, runs] : by_scenario) {
    const std::string s = slug(scenario);
    // Top-down trajectories: the ground truth once, each mode's latest estimate aligned.
    json series = json::array();
    for (const RunRecord* r : runs) {
      if (r->groundtruth.empty()) continue;
      series.push_back({{"label", "ground truth"}, {"tum", r->groundtruth}, {"style", "gt"}});
      break;
    }
    for (const RunRecord* r : runs) {
      if (r->trajectory.empty()) continue;
      json sj = {{"label", r->mode}, {"tum", r->trajectory}};
      if (r->has_metrics) sj["alignment"] = r->metrics["alignment"];
      series.push_back(sj);
    }
    if (series.size() >= 1)
      figures.push_back({{"id", "traj_" + s}, {"kind", "trajectories"},
                         {"title", scenario + ": top-down trajectories"}, {"series", series}});
    json metric_series = json::array();
    for (const RunRecord* r : runs)
      if (r->has_metrics && r->metrics.contains("samples"))
        metric_series.push_back({{"label", r->mode}, {"metrics", (work / ("m_" + slug(r->entry()) + ".json")).string()}});
    for (const RunRecord* r : runs)
      if (r->has_metrics && r->metrics.contains("samples")) {
        std::ofstream f(work / ("m_" + slug(r->entry()) + ".json"));
        f << r->metrics.dump();
      }
    if (!metric_series.empty()) {
      figures.push_back({{"id", "re_" + s}, {"kind", "re_boxplot"},
                         {"title", scenario + ": relative error"}, {"series", metric_series}});
      figures.push_back({{"id", "ate_" + s}, {"kind", "error_over_time"},
                         {"title", scenario + ": position error after alignment"}, {"series", metric_series}});
    }
    // Trends across runs, per mode, on one axis of every run of the scenario (by time, commit).
    std::vector<std::pair<std::string, std::string>> keys;  // (time, commit)
    for (const RunRecord& r : tree.runs)
      if (r.scenario == scenario && r.has_metrics) keys.emplace_back(r.time, r.commit);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    json run_labels = json::array();
    for (const auto& [time, commit] : keys) run_labels.push_back(commit.substr(0, 8) + "\n" + time.substr(0, 10));
    json trend = json::array();
    for (const RunRecord* latest : runs) {
      // One point per run, or per seed group at its newest member, with its 95 % interval.
      json xi = json::array(), y_ate = json::array(), y_re = json::array(), e_ate = json::array(),
           e_re = json::array();
      for (const RunGroup& g : tree.groups(latest->entry())) {
        if (g.values.empty()) continue;
        xi.push_back(std::lower_bound(keys.begin(), keys.end(), std::make_pair(g.latest->time, g.latest->commit)) -
                     keys.begin());
        auto get = [&](const char* k, json* y, json* e) {
          const auto it = g.values.find(k);
          y->push_back(it == g.values.end() ? json(nullptr) : json(it->second));
          const auto sp = g.spreads.find(k);
          e->push_back(sp == g.spreads.end() ? json(nullptr) : json(sp->second.ci95Half()));
        };
        get("summary.ate_trans_m_rmse", &y_ate, &e_ate);
        get("summary.re_trans_perc_mean", &y_re, &e_re);
      }
      trend.push_back({{"label", latest->mode}, {"xi", xi}, {"ate", y_ate}, {"re", y_re}, {"ate_err", e_ate},
                       {"re_err", e_re}});
    }
    if (!keys.empty())
      figures.push_back({{"id", "trend_" + s}, {"kind", "trend"}, {"runs", run_labels},
                         {"title", scenario + ": trend across runs"}, {"series", trend}});
  }
  // Robustness curves: each sweep's metrics against the swept value, one line a mode.
  for (const Sweep& sw : sweepsOf(tree)) {
    json series = json::array();
    for (const auto& [mode, cells] : sw.cells) {
      json re = json::array(), re_err = json::array(), rot = json::array(), fb = json::array();
      for (const SweepCell& c : cells) {
        re.push_back(orNull(c.re));
        re_err.push_back(orNull(c.re_ci95));
        rot.push_back(orNull(c.rot));
        fb.push_back(orNull(c.fallback));
      }
      series.push_back(
          {{"label", mode}, {"x", sw.values}, {"re", re}, {"re_err", re_err}, {"rot", rot}, {"fallback", fb}});
    }
    figures.push_back({{"id", sweepId(sw)}, {"kind", "robustness"}, {"xlabel", sw.field},
                       {"title", sw.scenario + ": robustness to " + sw.field}, {"series", series}});
  }
  if (figures.empty()) return out;
  for (json& f : figures) f["out"] = (work / (f["id"].get<std::string>() + ".png")).string();
  const fs::path spec = work / "plots.json";
  {
    std::ofstream f(spec);
    f << json{{"figures", figures}}.dump(1);
  }
  const std::string script = o.plots_script.empty() ? defaultPlotsScript() : o.plots_script;
  const std::string log = (work / "plots.log").string();
  const std::string cmd = "'" + o.python + "' '" + script + "' '" + spec.string() + "' > '" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::string tail;
    try {
      tail = readFile(log);
    } catch (const InputError&) {
    }
    if (tail.size() > 600) tail = "..." + tail.substr(tail.size() - 600);
    warnings.push_back("plots: " + o.python + " " + script + " failed (exit " + std::to_string(rc) +
                       "): " + tail);
  }
  for (const json& f : figures) {
    const fs::path p = f["out"].get<std::string>();
    if (fs::exists(p)) out[f["id"].get<std::string>()] = p;
    else if (rc == 0) warnings.push_back("plots: " + p.filename().string() + " was not produced");
  }
  return out;
}

}  // namespace

DashboardSummary writeDashboard(const ResultsTree& tree, const DashboardOptions& o) {
  DashboardSummary sum;
  sum.warnings = tree.warnings;
  const fs::path out_path = o.output;
  fs::path work = fs::temp_directory_path() / ("vilivo-dashboard-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  std::map<std::string, fs::path> plots;
  if (o.plots) plots = makePlots(tree, o, work, sum.warnings);
  if (!o.figures_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.figures_dir, ec);
    for (const auto& [id, path] : plots) {
      fs::copy_file(path, fs::path(o.figures_dir) / (id + ".png"), fs::copy_options::overwrite_existing, ec);
      if (ec) sum.warnings.push_back("--figures: " + o.figures_dir + ": " + ec.message());
    }
  }

  std::ostringstream h;
  auto img = [&](const fs::path& p, const std::string& alt, const std::string& cls) {
    h << "<img class=\"" << cls << "\" alt=\"" << htmlEscape(alt) << "\" src=\"" << dataUri(p) << "\">\n";
    ++sum.images;
  };
  char now[64];
  const std::time_t t = std::time(nullptr);
  std::strftime(now, sizeof now, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
    << htmlEscape(o.title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:.3em .6em;text-align:right}th{background:#eee}"
       "td.name{text-align:left}tr.fail td.status{background:#f4b6b6;font-weight:bold}"
       "tr.pass td.status{background:#bfe8bf}tr.nobaseline td.status{background:#eee}"
       "td.bad{color:#b00;font-weight:bold}img.plot{max-width:100%;border:1px solid #ddd;margin:.3em}"
       "img.inspect{max-width:24%;margin:.2em;border:1px solid #ddd}.warn{color:#a60}"
       "small{color:#666}\n</style></head>\n<body>\n";
  h << "<h1>" << htmlEscape(o.title) << "</h1>\n<p><small>generated " << now << " by vilivo dashboard; "
    << tree.runs.size() << " runs";
  if (o.baseline)
    h << "; baseline checks: value &le; baseline &times; (1 + relative) + absolute, or for a baseline over "
         "seeds, mean &le; baseline mean + the 95 % interval of the difference + absolute (docs/dashboard.md)";
  h << "</small></p>\n";

  // The table: the latest run of each scenario/mode.
  h << "<table id=\"results\">\n<thead><tr><th>scenario</th><th>mode</th><th>run</th><th>commit</th>"
       "<th>time</th><th>segmenter</th><th>seg. IoU</th>";
  for (const auto& [k, head] : tableColumns()) h << "<th>" << htmlEscape(head) << "</th>";
  h << "<th>status</th></tr></thead>\n<tbody>\n";
  for (const RunGroup& g : tree.latestGroups()) {
    const RunRecord* r = g.latest;
    const bool seeds = g.seeds() >= 2;
    std::vector<MetricCheck> checks;
    bool has_entry = false;
    if (o.baseline) {
      has_entry = o.baseline->entries.count(r->entry()) > 0;
      checks = checkAgainstBaseline(*o.baseline, r->entry(), g.values, &g.spreads);
    }
    const bool fail = anyRegression(checks);
    const std::string status = !has_entry ? "nobaseline" : fail ? "fail" : "pass";
    sum.checks.insert(sum.checks.end(), checks.begin(), checks.end());
    h << "<tr class=\"result-row " << status << "\" data-scenario=\"" << htmlEscape(r->scenario)
      << "\" data-mode=\"" << htmlEscape(r->mode) << "\" data-status=\"" << status << "\" data-seeds=\""
      << g.seeds() << "\">"
      << "<td class=\"name\">" << htmlEscape(r->scenario) << "</td><td class=\"name\">"
      << htmlEscape(r->mode) << "</td><td class=\"name\">"
      << htmlEscape(seeds ? g.name : r->run_id)
      << (seeds ? " <small>(" + std::to_string(g.seeds()) + " seeds: mean &plusmn; 95 % interval)</small>" : "")
      << (r->metrics_computed ? " <small>(evaluated here)</small>" : "") << "</td><td class=\"name\">"
      << htmlEscape(r->commit.substr(0, 12)) << "</td><td class=\"name\">" << htmlEscape(r->time) << "</td>"
      << "<td class=\"name\">" << (r->segmenter.empty() ? std::string("&ndash;") : htmlEscape(r->segmenter))
      << "</td><td>" << (r->segmentation_iou < 0.0 ? std::string("&ndash;") : fmt(r->segmentation_iou)) << "</td>";
    for (const auto& [k, head] : tableColumns()) {
      const auto v = g.values.find(k);
      const MetricCheck* c = nullptr;
      for (const MetricCheck& x : checks)
        if (x.metric == k) c = &x;
      const bool bad = c && c->status != MetricCheck::Status::kPass;
      h << "<td" << (bad ? " class=\"bad\"" : "") << ">"
        << (v == g.values.end() ? std::string("&ndash;") : fmt(v->second));
      if (const auto sp = g.spreads.find(k); sp != g.spreads.end())
        h << " <small>&plusmn; " << fmt(sp->second.ci95Half()) << "</small>";
      if (c) {
        h << " <small>&le; " << fmt(c->limit);
        if (c->by_spread)
          h << " (" << (c->value >= c->baseline ? "+" : "") << fmt(c->value - c->baseline) << " against &plusmn;"
            << fmt(c->interval) << ")";
        h << "</small>";
      }
      h << "</td>";
    }
    std::string status_text = !has_entry ? "no baseline" : fail ? "FAIL" : "pass";
    if (fail) {
      std::string which;
      for (const MetricCheck& c : checks)
        if (c.status != MetricCheck::Status::kPass)
          which += (which.empty() ? "" : ", ") + c.metric +
                   (c.status == MetricCheck::Status::kMissing ? " missing" : "");
      status_text += " <small>(" + htmlEscape(which) + ")</small>";
    }
    h << "<td class=\"status\">" << status_text << "</td></tr>\n";
    ++sum.rows;
  }
  h << "</tbody></table>\n";
  if (o.baseline) {
    // Baseline entries with no run at all are failures too.
    for (const auto& [entry, values] : o.baseline->entries) {
      bool found = false;
      for (const RunRecord* r : tree.latest()) found |= r->entry() == entry;
      if (found) continue;
      for (const auto& [metric, base] : values) {
        MetricCheck c;
        c.entry = entry;
        c.metric = metric;
        c.baseline = base;
        c.value = std::nan("");
        c.status = MetricCheck::Status::kMissing;
        sum.checks.push_back(c);
      }
      h << "<p class=\"warn missing-entry\">baseline entry <b>" << htmlEscape(entry)
        << "</b> has no run in the results: FAIL</p>\n";
    }
  }
  sum.regression = anyRegression(sum.checks);
  h << "<p id=\"verdict\" data-regression=\"" << (sum.regression ? "true" : "false") << "\">"
    << (o.baseline ? (sum.regression ? "<b>Regression against the baseline.</b>" : "No regression against the baseline.")
                   : "No baseline given.")
    << "</p>\n";
  if (!sum.warnings.empty()) {
    h << "<h2>Warnings</h2>\n<ul class=\"warn\">\n";
    for (const std::string& w : sum.warnings) h << "<li>" << htmlEscape(w) << "</li>\n";
    h << "</ul>\n";
  }

  // Robustness: each sweep as a table (RE translation, RE rotation, share of frames on the
  // odometry, per mode and value) and its curves.
  const std::vector<Sweep> sweeps = sweepsOf(tree);
  if (!sweeps.empty()) h << "<h2>Robustness</h2>\n";
  for (const Sweep& sw : sweeps) {
    h << "<section class=\"sweep\" id=\"" << sweepId(sw) << "\">\n<h3>" << htmlEscape(sw.scenario)
      << ": <code>" << htmlEscape(sw.field) << "</code></h3>\n<table class=\"sweep-table\"><thead><tr><th>mode</th>";
    for (double v : sw.values) h << "<th>" << fmt(v) << "</th>";
    h << "</tr></thead>\n<tbody>\n";
    for (const auto& [mode, cells] : sw.cells) {
      h << "<tr data-mode=\"" << htmlEscape(mode) << "\"><td class=\"name\">" << htmlEscape(mode) << "</td>";
      for (const SweepCell& c : cells) {
        h << "<td>" << (std::isnan(c.re) ? std::string("&ndash;") : fmt(c.re) + " %");
        if (!std::isnan(c.re_ci95)) h << " <small>&plusmn; " << fmt(c.re_ci95) << "</small>";
        h << "<br><small>" << (std::isnan(c.rot) ? std::string("&ndash;") : fmt(c.rot) + " deg/m") << "<br>"
          << (std::isnan(c.fallback) || mode == "odometry" ? std::string("") : fmt(100.0 * c.fallback) + " % fallback")
          << (c.seeds >= 2 ? "<br>" + std::to_string(c.seeds) + " seeds" : std::string("")) << "</small></td>";
      }
      h << "</tr>\n";
    }
    h << "</tbody></table>\n";
    if (const auto it = plots.find(sweepId(sw)); it != plots.end()) img(it->second, sw.scenario + " " + sw.field, "plot");
    h << "</section>\n";
  }

  // Per scenario: plots and inspection images.
  std::vector<std::string> scenarios;
  for (const RunRecord* r : tree.latest())
    if (scenarios.empty() || scenarios.back() != r->scenario) scenarios.push_back(r->scenario);
  for (const std::string& scenario : scenarios) {
    const std::string s = slug(scenario);
    h << "<section class=\"scenario\" id=\"scenario-" << s << "\">\n<h2>" << htmlEscape(scenario) << "</h2>\n";
    for (const char* id : {"traj_", "re_", "ate_", "trend_"}) {
      const auto it = plots.find(id + s);
      if (it != plots.end()) img(it->second, scenario + " " + id, "plot");
    }
    for (const RunRecord* r : tree.latest()) {
      if (r->scenario != scenario || r->inspection_images.empty()) continue;
      h << "<h3>" << htmlEscape(r->mode) << ": inspection images <small>(" << htmlEscape(r->run_id)
        << ")</small></h3>\n";
      for (const std::string& p : r->inspection_images)
        img(p, r->entry() + " " + fs::path(p).filename().string(), "inspect");
    }
    h << "</section>\n";
  }
  // For the browser test and for readers: count the images that decoded.
  h << "<script>\nwindow.addEventListener('load', function () {\n"
       "  var imgs = document.images, ok = 0;\n"
       "  for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;\n"
       "  document.body.setAttribute('data-images-total', imgs.length);\n"
       "  document.body.setAttribute('data-images-loaded', ok);\n"
       "});\n</script>\n</body></html>\n";
  writeFileAtomic(out_path.string(), h.str());
  std::error_code ec;
  fs::remove_all(work, ec);
  return sum;
}

}  // namespace vilivo::eval
