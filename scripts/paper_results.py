#!/usr/bin/python3
"""Writes the paper's evaluation section, reproduced, from a ViLiVO results tree.

Reads RESULTS/<scenario>/<mode>/<run>/ (run.json, metrics.json with samples, trajectory.tum,
groundtruth.tum, diagnostics.csv; see docs/dashboard.md and docs/eval-metrics.md) for the four
Table I scenarios (outdoor-park, outdoor-navi, indoor-park, indoor-navi), the two Fig. 8 hard
cases (fig8-scan-poor, fig8-feature-poor) and any other scenario found, in the modes scan-only,
feature-only, scan+feature and odometry (CAN dead reckoning, our stand-in for the paper's
ORB-SLAM2 baseline). It takes the run named by --run in every scenario/mode, or else the latest
by run.json time, and writes one markdown page with: what was run and how to reproduce it,
Table I beside the paper's values, an accuracy table, the analogues of the paper's Figs. 5-11
(PNG, matplotlib Agg), the paper's findings each checked against the data with a stated
criterion and a verdict, and an optional hand-written discussion. Missing scenarios and modes
are said on the page; a missing RESULTS folder or a malformed JSON/TUM file exits 2 naming the
path. Run with Debian's /usr/bin/python3 (numpy, matplotlib):

  /usr/bin/python3 scripts/paper_results.py RESULTS -o docs/results.md [--figures DIR]
      [--run NAME] [--discussion FILE] [--title TEXT] [--wall-time SECONDS] [--machine TEXT]
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
import numpy as np  # noqa: E402

VO_MODES = ["scan-only", "feature-only", "scan+feature"]
MODES = VO_MODES + ["odometry"]
FUSED, ODOM = "scan+feature", "odometry"
COLORS = {"scan-only": "#d62728", "feature-only": "#1f77b4", "scan+feature": "#2ca02c",
          "odometry": "#ff7f0e"}
# The paper's Table I: length (m), mean and max speed (m/s).
TABLE1 = {"outdoor-park": (37.12, 0.30, 0.71), "outdoor-navi": (198.50, 0.68, 0.97),
          "indoor-park": (69.90, 0.52, 1.15), "indoor-navi": (128.38, 0.64, 0.96)}
# The Fig. 8 hard cases and the single mode each is meant to break.
HARD = {"fig8-scan-poor": "scan-only", "fig8-feature-poor": "feature-only"}
HARD_TEXT = {"fig8-scan-poor": "few scan points, rich ground texture (Fig. 8 left)",
             "fig8-feature-poor": "few features, many scan points (Fig. 8 right)"}


class InputError(Exception):
    pass


# ----------------------------------------------------------------------------- reading

def read_json(path):
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError("%s: malformed JSON: %s" % (path, e))
    if not isinstance(d, dict):
        raise InputError("%s: malformed JSON: expected an object" % path)
    return d


def read_tum(path):
    """TUM poses as an (n, 8) array: t tx ty tz qx qy qz qw."""
    rows = []
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                line = line.strip()
                if not line or line.startswith("#"):
                    continue
                fields = line.split()
                if len(fields) != 8:
                    raise InputError("%s:%d: expected 8 numbers, found %d fields" % (path, n, len(fields)))
                try:
                    v = [float(x) for x in fields]
                except ValueError:
                    raise InputError("%s:%d: expected numbers, found %r" % (path, n, line[:60]))
                if not all(math.isfinite(x) for x in v):
                    raise InputError("%s:%d: expected finite numbers" % (path, n))
                rows.append(v)
    except OSError as e:
        raise InputError("%s: %s" % (path, e))
    if len(rows) < 2:
        raise InputError("%s: malformed TUM file: fewer than two poses" % path)
    return np.array(rows)


def read_fallback_fraction(path):
    """Fraction of frames whose `fallback` column is not `none`, or None without data."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "fallback" not in rows[0]:
        return None
    return sum(1 for r in rows if r["fallback"] not in ("none", "")) / float(len(rows))


class Run:
    """The selected run of one scenario/mode, loaded and validated."""

    def __init__(self, scenario, mode, name, path, notes):
        self.scenario, self.mode, self.name, self.path = scenario, mode, name, path
        rj = os.path.join(path, "run.json")
        self.info = read_json(rj) if os.path.isfile(rj) else {}
        if not self.info:
            notes.append("%s: no run.json" % path)
        mj = os.path.join(path, "metrics.json")
        self.metrics = read_json(mj) if os.path.isfile(mj) else None
        if self.metrics is None:
            notes.append("%s: no metrics.json; accuracy numbers are missing" % path)
        elif self.metrics.get("schema") != "vilivo-eval-metrics/1":
            raise InputError("%s: expected schema vilivo-eval-metrics/1, found %r"
                             % (mj, self.metrics.get("schema")))
        self.traj = self._tum("trajectory.tum")
        self.gt = self._tum("groundtruth.tum")
        frac = read_fallback_fraction(os.path.join(path, "diagnostics.csv"))
        if frac is None and mode != ODOM and self.info.get("frames"):
            frac = float(self.info.get("odometry_fallbacks", 0)) / self.info["frames"]
        self.fallback_fraction = None if mode == ODOM else frac

    def _tum(self, name):
        p = os.path.join(self.path, name)
        return read_tum(p) if os.path.isfile(p) else None

    # The seeds' means of the workflow's merged table, when there is one: the findings and the
    # pooled figures are then over the seeds, not the first seed's run.
    seed_means = None

    def summary(self, key):
        if self.seed_means is not None and key in self.seed_means:
            return float(self.seed_means[key]["mean"])
        v = (self.metrics or {}).get("summary", {}).get(key)
        return float(v) if v is not None else None

    def aligned_xy(self):
        a = (self.metrics or {}).get("alignment") or {}
        p = self.traj[:, 1:4]
        R = np.array(a.get("rotation", np.eye(3).tolist()), dtype=float)
        p = float(a.get("scale", 1.0)) * p.dot(R.T) + np.array(a.get("translation", [0, 0, 0]))
        return p[:, 0], p[:, 1]

    def re_samples(self):
        """{label: (trans_perc array, rot_deg_per_m array)} from the metrics' samples."""
        m = self.metrics or {}
        length = {r["label"]: r.get("length_m") for r in m.get("relative_error", [])}
        out = {}
        for s in m.get("samples", {}).get("relative_error", []):
            L = length.get(s["label"])
            rot = np.array(s.get("rot_deg", []), dtype=float) / L if L else np.array([])
            out[s["label"]] = (np.array(s.get("trans_perc", []), dtype=float), rot)
        return out


def load_tree(root, run_name):
    """Returns ({(scenario, mode): Run}, [scenario, ...] in page order, notes)."""
    if not os.path.isdir(root):
        raise InputError("%s: results folder not found" % root)
    runs, notes = {}, []
    found = sorted(d for d in os.listdir(root)
                   if not d.startswith(".") and os.path.isdir(os.path.join(root, d)))
    for scenario in found:
        for mode in MODES:
            mdir = os.path.join(root, scenario, mode)
            names = sorted(d for d in os.listdir(mdir) if not d.startswith(".")
                           and os.path.isdir(os.path.join(mdir, d))) if os.path.isdir(mdir) else []
            if run_name is not None:
                names = [n for n in names if n == run_name]
            if not names:
                continue
            def key(n):
                rj = os.path.join(mdir, n, "run.json")
                return (str(read_json(rj).get("time", "")) if os.path.isfile(rj) else "", n)
            name = max(names, key=key)
            runs[(scenario, mode)] = Run(scenario, mode, name, os.path.join(mdir, name), notes)
    known = list(TABLE1) + list(HARD)
    scenarios = known + [s for s in found if s not in known]
    return runs, scenarios, notes


# ----------------------------------------------------------------------------- numbers

def fmt(v, digits=2):
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else "%.*f" % (digits, v)


def scenario_gt(runs, scenario):
    for mode in [FUSED, "feature-only", "scan-only", ODOM]:
        r = runs.get((scenario, mode))
        if r is not None and r.gt is not None:
            return r
    return None


def gt_stats(gt):
    """Path length (m), mean speed (length / duration) and max speed (per pose step), m/s."""
    step = np.linalg.norm(np.diff(gt[:, 1:4], axis=0), axis=1)
    dt = np.diff(gt[:, 0])
    duration = gt[-1, 0] - gt[0, 0]
    length = float(step.sum())
    ok = dt > 1e-9
    vmax = float((step[ok] / dt[ok]).max()) if ok.any() else None
    return length, (length / duration if duration > 0 else None), vmax, duration


def pooled(runs, modes, key="re_trans_perc_mean"):
    """Mean over the Table I scenarios that have all `modes` of the per-scenario summary values."""
    scen = [s for s in TABLE1 if all(runs.get((s, m)) and runs[(s, m)].summary(key) is not None
                                     for m in modes)]
    if not scen:
        return None, []
    return {m: float(np.mean([runs[(s, m)].summary(key) for s in scen])) for m in modes}, scen


# ----------------------------------------------------------------------------- figures

def label(mode):
    return "odometry alone" if mode == ODOM else mode


def plot_trajectories(ax, runs, scenario, modes):
    ref = scenario_gt(runs, scenario)
    drawn = False
    if ref is not None:
        ax.plot(ref.gt[:, 1], ref.gt[:, 2], "k--", lw=1.8, label="ground truth")
        ax.plot(ref.gt[0, 1], ref.gt[0, 2], "o", color="gray", ms=5)
        drawn = True
    for mode in modes:
        r = runs.get((scenario, mode))
        if r is None or r.traj is None:
            continue
        x, y = r.aligned_xy()
        ax.plot(x, y, color=COLORS[mode], lw=1.2, label=label(mode))
        drawn = True
    ax.set_title(scenario)
    if not drawn:
        ax.text(0.5, 0.5, "no results", ha="center", va="center", transform=ax.transAxes)
        ax.axis("off")
        return
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def fig_trajectories(path, runs, scenarios, modes, title):
    fig, axes = plt.subplots(1, len(scenarios), figsize=(6.5 * len(scenarios), 5.5), dpi=90,
                             squeeze=False)
    for ax, s in zip(axes[0], scenarios):
        plot_trajectories(ax, runs, s, modes)
    fig.suptitle(title)
    save(fig, path)


def fig_re_boxplot(path, runs, modes, title):
    """RE per length label pooled over the Table I scenarios, one box per mode (Figs. 7, 11)."""
    data, labels = {}, []
    for mode in modes:
        for s in TABLE1:
            r = runs.get((s, mode))
            for lab, (tr, rot) in (r.re_samples() if r else {}).items():
                if lab not in labels:
                    labels.append(lab)
                d = data.setdefault((mode, lab), ([], []))
                d[0].extend(tr)
                d[1].extend(rot)
    if not labels:
        return False
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), dpi=90)
    width = 0.8 / len(modes)
    for q, ax, ylabel in ((0, axes[0], "translation error (%)"), (1, axes[1], "rotation error (deg/m)")):
        for k, mode in enumerate(modes):
            vals, pos = [], []
            for i, lab in enumerate(labels):
                d = data.get((mode, lab), ([], []))[q]
                if d:
                    vals.append(d)
                    pos.append(i + (k - (len(modes) - 1) / 2.0) * width)
            if not vals:
                continue
            c = COLORS[mode]
            bp = ax.boxplot(vals, positions=pos, widths=width * 0.85, patch_artist=True,
                            showfliers=False, manage_ticks=False)
            for b in bp["boxes"]:
                b.set(facecolor=c, alpha=0.45, edgecolor=c)
            for part in ("whiskers", "caps", "medians"):
                for line in bp[part]:
                    line.set(color=c)
            ax.plot([], [], color=c, lw=6, alpha=0.45, label=label(mode))
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(labels)
        ax.set_xlabel("sub-trajectory length (share of each scenario's path)")
        ax.set_ylabel(ylabel)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    save(fig, path)
    return True


def fig_hard_cases(path, runs):
    fig, axes = plt.subplots(2, len(HARD), figsize=(13, 10), dpi=90,
                             gridspec_kw={"height_ratios": [3, 2]})
    for col, s in enumerate(HARD):
        plot_trajectories(axes[0][col], runs, s, MODES)
        ax = axes[1][col]
        if not any((s, m) in runs for m in MODES):
            ax.axis("off")
            continue
        x = np.arange(len(MODES))
        re = [runs[(s, m)].summary("re_trans_perc_mean") if (s, m) in runs else None for m in MODES]
        fb = [runs[(s, m)].fallback_fraction if (s, m) in runs else None for m in MODES]
        ax.bar(x - 0.2, [v or 0 for v in re], 0.4, color=[COLORS[m] for m in MODES], alpha=0.8)
        ax2 = ax.twinx()
        ax2.bar(x + 0.2, [100 * (v or 0) for v in fb], 0.4, color="white", edgecolor="gray",
                hatch="//", label="frames fallen back to odometry (%)")
        ax2.axhline(20, color="gray", ls=":", lw=1, label="20 % fallbacks: the mode breaks")
        ax2.set_ylim(0, 170)
        ax2.set_yticks(range(0, 101, 20))
        ax.set_ylim(0, 1.7 * max([v for v in re if v] + [1e-3]))
        for i in range(len(MODES)):
            ax.text(x[i] - 0.2, re[i] or 0, fmt(re[i]) if re[i] is not None else "missing",
                    ha="center", va="bottom", fontsize=8)
            ax2.text(x[i] + 0.2, 100 * (fb[i] or 0), "n/a" if fb[i] is None else "%.1f%%" % (100 * fb[i]),
                     ha="center", va="bottom", fontsize=8, color="gray")
        ax.set_xticks(x)
        ax.set_xticklabels(MODES)
        ax.set_ylabel("RE translation mean (%)")
        ax2.set_ylabel("fallback frames (%)")
        ax.set_title("%s: drift and odometry fallbacks" % s)
        h, l = ax2.get_legend_handles_labels()
        ax.legend([Patch(color="gray", alpha=0.8)] + h, ["RE translation mean (%), colour of the mode"] + l,
                  loc="upper right", fontsize=8)
    fig.suptitle("The two hard cases (Fig. 8 analogue)")
    save(fig, path)


def save(fig, path):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    print(path)


# ----------------------------------------------------------------------------- findings

def verdict(ok):
    return "**holds**" if ok else "**does not hold**"


def finding(title, criterion, measured, result):
    return ["### %s" % title, "", "- criterion: %s" % criterion] + \
        ["- measured: %s" % m for m in measured] + ["- verdict: %s" % result, ""]


def findings(runs):
    """Markdown lines: each finding of the paper with its criterion, numbers and verdict."""
    out = ["Pooled = the mean, over the Table I scenarios that have every VO mode, of the per-scenario "
           "`summary` values of metrics.json (RE translation mean over the lengths in %, RE rotation "
           "mean in deg/m).", ""]
    tr, scen = pooled(runs, VO_MODES)
    rot, _ = pooled(runs, VO_MODES, "re_rot_deg_per_m_mean")
    none = ["cannot be checked: no Table I scenario has the three VO modes with metrics"]
    where = "pooled over %s: " % ", ".join(scen) if scen else ""

    crit = ("ratio of scan-only pooled RE translation to the mean of feature-only and scan+feature; "
            "holds for 1.5 to 3, holds more strongly above 3, does not hold below 1.5")
    if tr:
        ratio = tr["scan-only"] / (0.5 * (tr["feature-only"] + tr[FUSED]))
        m = [where + ", ".join("%s %s %%" % (k, fmt(tr[k], 3)) for k in VO_MODES) + "; ratio %.2f" % ratio]
        v = "**holds more strongly**" if ratio > 3 else verdict(ratio >= 1.5)
    out += finding('a. "scan-only drifts about twice the others"', crit, m if tr else none,
                   v if tr else "—")

    crit = "scan+feature / feature-only pooled RE translation in [1.0, 1.5]"
    if tr:
        ratio = tr[FUSED] / tr["feature-only"]
        m = [where + "scan+feature %s %%, feature-only %s %%; ratio %.2f"
             % (fmt(tr[FUSED], 3), fmt(tr["feature-only"], 3), ratio)]
        v = verdict(1.0 <= ratio <= 1.5) + (" (the fusion drifts less than feature-only)" if ratio < 1.0
                                            else " (the fusion drifts much more)" if ratio > 1.5 else "")
    out += finding('b. "scan+feature translation slightly above feature-only"', crit,
                   m if tr else none, v if tr else "—")

    crit = "scan+feature has the lowest pooled RE rotation of the three VO modes"
    if rot:
        best = min(VO_MODES, key=lambda k: rot[k])
        m = [where + ", ".join("%s %s deg/m" % (k, fmt(rot[k], 4)) for k in VO_MODES) + "; lowest: " + best]
    out += finding('c. "scan+feature rotation best"', crit, m if rot else none,
                   verdict(best == FUSED) if rot else "—")

    crit = ("in fig8-scan-poor scan-only breaks and in fig8-feature-poor feature-only breaks; a mode "
            "breaks when its RE translation mean is above 2x the fusion's or more than 20 % of its frames "
            "fell back to the odometry; the fusion does not break when its RE translation mean is below "
            "the odometry's. Each half holds when its mode breaks and the fusion does not")
    out += ["### d. \"the two hard cases break one single mode each but not the fusion\"", "",
            "- criterion: " + crit]
    halves = []
    for s, mode in HARD.items():
        r, f, o = runs.get((s, mode)), runs.get((s, FUSED)), runs.get((s, ODOM))
        re = [x.summary("re_trans_perc_mean") if x else None for x in (r, f, o)]
        if None in re:
            out.append("- %s: cannot be checked, no metrics for %s" % (s, ", ".join(
                k for k, v in zip((mode, FUSED, ODOM), re) if v is None)))
            continue
        fb = r.fallback_fraction or 0.0
        breaks = re[0] > 2 * re[1] or fb > 0.2
        fused_ok = re[1] < re[2]
        out.append("- %s: %s RE %s %% (%.2fx the fusion's), %.1f %% of its frames fell back -> %s; "
                   "scan+feature RE %s %% (%.1f %% fallbacks) vs odometry %s %% -> the fusion %s. "
                   "Verdict for this half: %s" % (
                       s, mode, fmt(re[0], 3), re[0] / re[1] if re[1] else float("inf"), 100 * fb,
                       "breaks" if breaks else "does not break", fmt(re[1], 3),
                       100 * (f.fallback_fraction or 0.0), fmt(re[2], 3),
                       "does not break" if fused_ok else "breaks too", verdict(breaks and fused_ok)))
        halves.append(breaks and fused_ok)
    out += ["- verdict, both halves: %s" % (verdict(all(halves)) if len(halves) == len(HARD) else "—"), ""]

    crit = ("in every Table I scenario each VO mode's RE translation mean is below the odometry's "
            "(the hard cases are listed too but not counted)")
    checked, failed = 0, []
    rows = ["| scenario | odometry RE (%) | " + " | ".join(VO_MODES) + " |",
            "|---|---:|" + "---:|" * len(VO_MODES)]
    for s in list(TABLE1) + list(HARD):
        o = runs.get((s, ODOM))
        if o is None or o.summary("re_trans_perc_mean") is None:
            continue
        ov = o.summary("re_trans_perc_mean")
        cells = []
        for k in VO_MODES:
            v = runs[(s, k)].summary("re_trans_perc_mean") if (s, k) in runs else None
            if v is None:
                cells.append("—")
                continue
            word = "beats" if v < ov else ("equal (all odometry)" if abs(v - ov) <= 1e-9 * max(1.0, ov) else "**worse**")
            cells.append("%s %s" % (fmt(v, 3), word))
            if s in TABLE1:
                checked += 1
                if v >= ov:
                    failed.append("%s/%s" % (s, k))
        rows.append("| %s%s | %s | %s |" % (s, "" if s in TABLE1 else " (not counted)", fmt(ov, 3),
                                            " | ".join(cells)))
    m = ["%d Table I scenario/mode pairs; worse than the odometry: %s"
         % (checked, ", ".join(failed) or "none")] if checked else \
        ["cannot be checked: no Table I scenario has the odometry and a VO mode with metrics"]
    out += finding('e. "every VO mode beats the odometry alone"', crit, m,
                   verdict(not failed) if checked else "—")
    return out + (rows if checked else [])


# ----------------------------------------------------------------------------- the page

def header(runs, args):
    used = list(runs.values())
    commits = sorted({str(r.info.get("commit", "unknown")) for r in used})
    times = sorted(str(r.info["time"]) for r in used if r.info.get("time"))
    segs = sorted({str(r.info["segmenter"]) for r in used if r.mode != ODOM and r.info.get("segmenter")})
    seeded = bool(args.run and "," in args.run)
    names = args.run.split(",") if seeded else sorted({r.name for r in used})
    lines = ["# %s" % args.title, "",
             "Generated by `scripts/paper_results.py` from `%s`; it follows the evaluation section of "
             "the ViLiVO paper (IROS 2019). The vehicle odometry alone (CAN dead reckoning) stands in "
             "for the paper's ORB-SLAM2 baseline, which is not run here." % args.results, "",
             "- commit%s: %s" % ("s" * (len(commits) > 1), ", ".join("`%s`" % c for c in commits) or "—"),
             "- run%s: %s" % ("s" * (len(names) > 1), ", ".join("`%s`" % n for n in names) or "—")
 + (" (the seeds: numbers are their means, the figures the first's)" if seeded else ""),
             "- time: %s" % ((times[0] if times[0] == times[-1] else "%s to %s" % (times[0], times[-1]))
                             if times else "—"),
             "- segmenter: %s" % (", ".join("`%s`" % s for s in segs) or "—")]
    if args.machine:
        lines.append("- machine: %s" % args.machine)
    if args.wall_time is not None:
        w = int(round(args.wall_time))
        lines.append("- wall time: %d s%s" % (w, " (%d h %02d min)" % (w // 3600, w % 3600 // 60)
                                               if w >= 3600 else " (%d min %02d s)" % divmod(w, 60)))
    lines += ["", "Reproduce with `bash scripts/reproduce-paper.sh` (see the script's header for a "
              "subset of the scenarios or a quick look at the first frames).", ""]
    return lines


def table1(runs, scenarios):
    lines = ["## Table I: the scenarios", "",
             "Length: path length of `groundtruth.tum`; mean speed: length / duration; max speed: over "
             "consecutive ground-truth poses. Paper values in parentheses.", "",
             "| scenario | length (m) | mean speed (m/s) | max speed (m/s) | duration (s) | frames |",
             "|---|---:|---:|---:|---:|---:|"]
    for s in scenarios:
        ref = scenario_gt(runs, s)
        paper = TABLE1.get(s)
        p = (lambda i: " (%.2f)" % paper[i]) if paper else (lambda i: "")
        if ref is None:
            if paper or any(k[0] == s for k in runs):
                lines.append("| %s | —%s | —%s | —%s | — | — |" % (s, p(0), p(1), p(2)))
            continue
        length, vmean, vmax, dur = gt_stats(ref.gt)
        lines.append("| %s | %.2f%s | %s%s | %s%s | %.1f | %s |" % (
            s, length, p(0), fmt(vmean), p(1), fmt(vmax), p(2), dur, ref.info.get("frames", "—")))
    return lines + [""]


def load_table(path):
    """{(scenario, mode folder): metrics} of the workflow's merged table (vilivo-table/1)."""
    t = read_json(path)
    if t.get("schema") != "vilivo-table/1":
        raise InputError("%s: schema: expected vilivo-table/1" % path)
    return {(r["scenario"], r["mode"]): r for r in t["rows"]}


def with_interval(row, key, digits, fallback):
    """mean ± 95 % half-width over the seeds of a merged-table row, else the single run's value."""
    if row is None or key not in row["metrics"]:
        return fallback
    m = row["metrics"][key]
    if m.get("ci95_half") is None:
        return fmt(m["mean"], digits)
    return "%s ± %s" % (fmt(m["mean"], digits), fmt(m["ci95_half"], digits))


def accuracy_table(runs, scenarios, table=None):
    seeds = ""
    if table:
        ns = sorted({len(r["seeds"]) for r in table.values()})
        seeds = (" With the workflow's seeds (%s a configuration): RE and ATE are the mean over the seeds ± the "
                 "95 %% confidence interval of the mean (Student's t); fallbacks, keyframes and times are the "
                 "first seed's." % "/".join(str(n) for n in ns))
    lines = ["## Accuracy per scenario and mode", "",
             "RE means are averaged over the RE lengths (`summary` of metrics.json); ATE after the "
             "metrics' alignment. Fallbacks: frames whose pose came from the odometry check." + seeds, "",
             "| scenario | mode | RE trans. mean (%) | RE rot. mean (deg/m) | ATE trans. RMSE (m) | "
             "ATE rot. RMSE (deg) | odometry fallbacks | keyframes | median ms/frame |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in scenarios:
        if not any(k[0] == s for k in runs):
            continue
        for m in MODES:
            r = runs.get((s, m))
            if r is None:
                lines.append("| %s | %s | missing | | | | | | |" % (s, m))
                continue
            i = r.info
            fb = "—" if m == ODOM else str(i.get("odometry_fallbacks", "—"))
            if r.fallback_fraction is not None:
                fb += " (%.1f %%)" % (100 * r.fallback_fraction)
            ms = "—" if m == ODOM or i.get("frame_ms_median") is None else "%.1f" % i["frame_ms_median"]
            row = table.get((s, m)) if table else None
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                s, m, with_interval(row, "re_trans_perc_mean", 3, fmt(r.summary("re_trans_perc_mean"), 3)),
                with_interval(row, "re_rot_deg_per_m_mean", 4, fmt(r.summary("re_rot_deg_per_m_mean"), 4)),
                with_interval(row, "ate_trans_m_rmse", 3, fmt(r.summary("ate_trans_m_rmse"), 3)),
                with_interval(row, "ate_rot_deg_rmse", 2, fmt(r.summary("ate_rot_deg_rmse"), 2)), fb,
                i.get("keyframes", "—"), ms))
    return lines + [""]


def figures_section(runs, figdir, outdir):
    lines = ["## Figures", ""]
    outdoor, indoor = list(TABLE1)[:2], list(TABLE1)[2:]
    traj = "top-down, ground truth dashed, estimates aligned as in their metrics"
    box = ("RE per sub-trajectory length pooled over the Table I scenarios present (whiskers 1.5 IQR, "
           "outliers not drawn)")
    specs = [  # (figure number, file, scenarios it needs, drawing, caption)
        (5, "fig5_modes_outdoor.png", outdoor, lambda p: fig_trajectories(
            p, runs, outdoor, MODES, "ViLiVO in three modes, outdoor (Fig. 5 analogue)"),
         "trajectories of the three modes and the odometry alone, outdoor; " + traj),
        (6, "fig6_modes_indoor.png", indoor, lambda p: fig_trajectories(
            p, runs, indoor, MODES, "ViLiVO in three modes, indoor (Fig. 6 analogue)"),
         "trajectories of the three modes and the odometry alone, indoor; " + traj),
        (7, "fig7_modes_relative_error.png", list(TABLE1), lambda p: fig_re_boxplot(
            p, runs, MODES, "Overall RE of the modes, Table I scenarios pooled (Fig. 7 analogue)"),
         box + ", one box per mode (the paper's modes_relative_error)"),
        (8, "fig8_hard_cases.png", list(HARD), lambda p: fig_hard_cases(p, runs),
         "the hard cases, %s. Top: trajectories, %s; bottom: RE translation mean per mode (solid) and "
         "share of frames that fell back to the odometry (hatched)"
         % ("; ".join("%s: %s" % kv for kv in HARD_TEXT.items()), traj)),
        (9, "fig9_baseline_outdoor.png", outdoor, lambda p: fig_trajectories(
            p, runs, outdoor, [FUSED, ODOM], "scan+feature vs the odometry alone, outdoor (Fig. 9 analogue)"),
         "scan+feature against the odometry baseline, outdoor; " + traj),
        (10, "fig10_baseline_indoor.png", indoor, lambda p: fig_trajectories(
            p, runs, indoor, [FUSED, ODOM], "scan+feature vs the odometry alone, indoor (Fig. 10 analogue)"),
         "scan+feature against the odometry baseline, indoor; " + traj),
        (11, "fig11_baseline_relative_error.png", list(TABLE1), lambda p: fig_re_boxplot(
            p, runs, [FUSED, ODOM], "Overall RE, scan+feature vs odometry alone (Fig. 11 analogue)"),
         box + ", scan+feature and the odometry alone"),
    ]
    for n, name, scen, draw, caption in specs:
        path = os.path.join(figdir, name)
        if any((s, m) in runs for s in scen for m in MODES) and draw(path) is not False:
            lines += ["![%s](%s)" % (name[:-4], os.path.relpath(path, outdir)), "",
                      "*Fig. %d analogue: %s.*" % (n, caption), ""]
        else:
            lines += ["Fig. %d analogue: not drawn, no results (or no RE samples) for %s."
                      % (n, ", ".join(scen)), ""]
    others = sorted({s for s, _ in runs if s not in TABLE1 and s not in HARD})
    if others:
        lines += ["Scenarios outside the paper's set (%s) are in the tables only." % ", ".join(others), ""]
    return lines


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="results tree RESULTS/<scenario>/<mode>/<run>/")
    ap.add_argument("-o", "--output", required=True, help="markdown page to write")
    ap.add_argument("--figures", help="folder for the PNGs (default: 'results' beside the page)")
    ap.add_argument("--run", help="run name to use in every scenario/mode (default: the latest); a comma "
                    "list names a configuration's seeds, the first for the figures")
    ap.add_argument("--table", help="the workflow's merged table (table.json): means and intervals over seeds")
    ap.add_argument("--discussion", help="markdown included verbatim under 'Discussion' if it exists")
    ap.add_argument("--title", default="ViLiVO: the paper's evaluation, reproduced in simulation")
    ap.add_argument("--wall-time", type=float, help="wall time of the whole reproduction, seconds")
    ap.add_argument("--machine", help="what machine it ran on")
    args = ap.parse_args(argv)
    outdir = os.path.dirname(os.path.abspath(args.output))
    figdir = args.figures or os.path.join(os.path.dirname(args.output) or ".", "results")
    try:
        first_run = args.run.split(",")[0] if args.run else None
        runs, scenarios, notes = load_tree(args.results, first_run)
        table = load_table(args.table) if args.table else None
        for (sc, mode), r in runs.items():
            if table and (sc, mode) in table:
                r.seed_means = table[(sc, mode)]["metrics"]
    except InputError as e:
        print("paper_results.py: %s" % e, file=sys.stderr)
        return 2

    lines = header(runs, args)
    wanted = list(TABLE1) + list(HARD)
    missing = [s for s in wanted if not any(k[0] == s for k in runs)]
    partial = ["%s (no %s)" % (s, ", ".join(m for m in MODES if (s, m) not in runs)) for s in wanted
               if s not in missing and any((s, m) not in runs for m in MODES)]
    if missing or partial or notes:
        lines += ["**Incomplete results%s:**" % (" for run `%s`" % args.run if args.run else ""), ""]
        lines += ["- missing scenarios: %s" % ", ".join(missing)] if missing else []
        lines += ["- missing modes: %s" % "; ".join(partial)] if partial else []
        lines += ["- %s" % n for n in notes] + [""]
    lines += table1(runs, scenarios)
    lines += accuracy_table(runs, scenarios, table)
    lines += figures_section(runs, figdir, outdir)
    lines += ["## Findings of the paper, checked", ""] + findings(runs) + [""]
    if args.discussion:
        if os.path.isfile(args.discussion):
            with open(args.discussion) as f:
                lines += ["## Discussion", "", f.read().rstrip("\n"), ""]
        else:
            print("paper_results.py: no discussion file %s, left out" % args.discussion, file=sys.stderr)
    os.makedirs(outdir, exist_ok=True)
    with open(args.output, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
