#!/usr/bin/python3
"""Plots of the ViLiVO evaluator (matplotlib, Debian's python3-matplotlib).

Run with Debian's interpreter, /usr/bin/python3 (a pyenv python3 on PATH may lack numpy):

  /usr/bin/python3 eval/plots.py SPEC.json
      Makes every figure listed in SPEC.json (written by `vilivo dashboard`):
      {"figures": [{"id", "kind", "title", "out", "series": [...]}, ...]} with kind
        trajectories     series: {"label", "tum", "style"?: "gt", "alignment"?: metrics alignment}
        re_boxplot       series: {"label", "metrics": metrics.json with samples}
        error_over_time  series: {"label", "metrics": metrics.json with samples}
        trend            "runs": [run labels]; series: {"label", "xi": [run indices], "ate": [...], "re": [...],
                         optional "ate_err", "re_err": [95 % half-widths or null] drawn as error bars}
        robustness       "xlabel"; series: {"label", "x": [sweep values], "re": [...], "rot": [...],
                         "fallback": [shares 0..1], optional "re_err": [95 % half-widths or null]}
                         (the odometry's series dashed, as the reference)

  /usr/bin/python3 eval/plots.py --metrics M.json [--gt GT.tum --est EST.tum] --out DIR
      The plots of one `vilivo eval` result: DIR/trajectories.png, re_boxplot.png,
      error_over_time.png.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            v = [float(x) for x in line.replace(",", " ").split()]
            if len(v) != 8:
                raise ValueError("%s: expected 8 numbers a line" % path)
            rows.append(v)
    return np.array(rows).reshape(-1, 8)


def aligned_positions(tum, alignment):
    p = tum[:, 1:4]
    if not alignment:
        return p
    s = float(alignment.get("scale", 1.0))
    R = np.array(alignment.get("rotation", np.eye(3).tolist()))
    t = np.array(alignment.get("translation", [0.0, 0.0, 0.0]))
    return s * p.dot(R.T) + t


def load_metrics(path):
    with open(path) as f:
        return json.load(f)


def fig_trajectories(fig, series, title):
    ax = fig.add_subplot(1, 1, 1)
    k = 0
    for s in series:
        tum = read_tum(s["tum"])
        if tum.shape[0] == 0:
            continue
        if s.get("style") == "gt":
            p = tum[:, 1:4]
            ax.plot(p[:, 0], p[:, 1], color="black", lw=2.0, ls="--", label=s["label"])
        else:
            p = aligned_positions(tum, s.get("alignment"))
            ax.plot(p[:, 0], p[:, 1], color=COLORS[k % len(COLORS)], lw=1.2, label=s["label"])
            k += 1
        ax.plot(p[0, 0], p[0, 1], "o", color="gray", ms=4)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title)


def fig_re_boxplot(fig, series, title):
    """Box plots per segment length, one box per series, as the paper's Fig. 7 and 11."""
    metrics = [(s["label"], load_metrics(s["metrics"])) for s in series]
    labels = []
    for _, m in metrics:
        for l in m.get("samples", {}).get("relative_error", []):
            if l["label"] not in labels:
                labels.append(l["label"])
    lengths = {}
    for _, m in metrics:
        for l in m.get("relative_error", []):
            lengths.setdefault(l["label"], l["length_m"])
    axes = [fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)]
    n = max(1, len(metrics))
    width = 0.8 / n
    for q, ax, ylabel in ((("trans_perc"), axes[0], "translation error (%)"),
                          (("rot_deg"), axes[1], "rotation error (deg)")):
        for k, (name, m) in enumerate(metrics):
            by_label = {l["label"]: l.get(q, []) for l in m.get("samples", {}).get("relative_error", [])}
            data, pos = [], []
            for i, lab in enumerate(labels):
                d = by_label.get(lab, [])
                if len(d) > 0:
                    data.append(d)
                    pos.append(i + (k - (n - 1) / 2.0) * width)
            if not data:
                continue
            c = COLORS[k % len(COLORS)]
            bp = ax.boxplot(data, positions=pos, widths=width * 0.9, patch_artist=True,
                            showfliers=False, manage_ticks=False)
            for b in bp["boxes"]:
                b.set(facecolor=c, alpha=0.45, edgecolor=c)
            for key in ("whiskers", "caps", "medians"):
                for line in bp[key]:
                    line.set(color=c)
            ax.plot([], [], color=c, lw=6, alpha=0.45, label=name)
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(["%s\n%.2f m" % (lab, lengths.get(lab, float("nan"))) for lab in labels],
                           fontsize=8)
        ax.set_xlabel("distance travelled (sub-trajectory length)")
        ax.set_ylabel(ylabel)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(title)


def fig_error_over_time(fig, series, title):
    ax1 = fig.add_subplot(2, 1, 1)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax1)
    t0 = None
    for k, s in enumerate(series):
        m = load_metrics(s["metrics"])
        a = m.get("samples", {}).get("ate", {})
        t = np.array(a.get("t", []))
        if t.size == 0:
            continue
        if t0 is None:
            t0 = t[0]
        c = COLORS[k % len(COLORS)]
        ax1.plot(t - t0, a["trans_m"], color=c, lw=1.0, label=s["label"])
        ax2.plot(t - t0, a["rot_deg"], color=c, lw=1.0, label=s["label"])
    ax1.set_ylabel("position error (m)")
    ax2.set_ylabel("rotation error (deg)")
    ax2.set_xlabel("time (s)")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax1.legend(loc="upper left", fontsize=8)
    ax1.set_title(title)


def fig_trend(fig, series, title, runs):
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    for k, s in enumerate(series):
        c = COLORS[k % len(COLORS)]
        for ax, key in ((ax1, "ate"), (ax2, "re")):
            y = np.array([np.nan if v is None else v for v in s[key]], dtype=float)
            ax.plot(s["xi"], y, "o-", color=c, label=s["label"])
            err = s.get(key + "_err")
            if err and any(e is not None for e in err):
                e = np.array([0.0 if v is None else v for v in err], dtype=float)
                ax.errorbar(s["xi"], y, yerr=e, fmt="none", ecolor=c, capsize=3, alpha=0.8)
    for ax in (ax1, ax2):
        ax.set_xticks(range(len(runs)))
        ax.set_xticklabels(runs, fontsize=7)
        ax.set_xlim(-0.5, len(runs) - 0.5)
    ax1.set_ylabel("ATE translation RMSE (m)")
    ax2.set_ylabel("RE translation mean (%)")
    for ax in (ax1, ax2):
        ax.set_xlabel("run (commit, date)")
        ax.grid(True, alpha=0.3)
    ax1.legend(loc="best", fontsize=8)
    fig.suptitle(title)


def fig_robustness(fig, series, title, xlabel):
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    keys = (("re", "RE translation mean (%)", 1.0), ("rot", "RE rotation mean (deg/m)", 1.0),
            ("fallback", "frames on the odometry (%)", 100.0))
    for k, s in enumerate(series):
        odometry = s["label"] == "odometry"
        c = "#555555" if odometry else COLORS[k % len(COLORS)]
        for ax, (key, _, scale) in zip(axes, keys):
            if odometry and key == "fallback":
                continue
            y = scale * np.array([np.nan if v is None else v for v in s[key]], dtype=float)
            ax.plot(s["x"], y, "--" if odometry else "o-", color=c, label=s["label"])
            err = s.get(key + "_err")
            if err and any(e is not None for e in err):
                e = scale * np.array([0.0 if v is None else v for v in err], dtype=float)
                ax.errorbar(s["x"], y, yerr=e, fmt="none", ecolor=c, capsize=3, alpha=0.8)
    for ax, (_, ylabel, _) in zip(axes, keys):
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel(ylabel)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title)


KINDS = {
    "trajectories": (fig_trajectories, (7, 6)),
    "re_boxplot": (fig_re_boxplot, (11, 4.5)),
    "error_over_time": (fig_error_over_time, (10, 5)),
    "trend": (fig_trend, (11, 4)),
    "robustness": (fig_robustness, (13, 4)),
}


def make(figure):
    fn, size = KINDS[figure["kind"]]
    fig = plt.figure(figsize=size, dpi=90)
    try:
        if figure["kind"] == "trend":
            fn(fig, figure["series"], figure.get("title", ""), figure.get("runs", []))
        elif figure["kind"] == "robustness":
            fn(fig, figure["series"], figure.get("title", ""), figure.get("xlabel", ""))
        else:
            fn(fig, figure["series"], figure.get("title", ""))
        fig.tight_layout()
        out = figure["out"]
        d = os.path.dirname(out)
        if d:
            os.makedirs(d, exist_ok=True)
        fig.savefig(out)
    finally:
        plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", nargs="?", help="figure spec JSON written by vilivo dashboard")
    ap.add_argument("--metrics", help="metrics.json of vilivo eval (with samples)")
    ap.add_argument("--gt", help="ground-truth TUM")
    ap.add_argument("--est", help="estimated TUM")
    ap.add_argument("--out", help="output folder for --metrics")
    a = ap.parse_args(argv)
    if a.spec:
        with open(a.spec) as f:
            figures = json.load(f)["figures"]
    elif a.metrics and a.out:
        m = load_metrics(a.metrics)
        figures = []
        if a.gt and a.est:
            figures.append({"kind": "trajectories", "title": "top-down trajectories",
                            "out": os.path.join(a.out, "trajectories.png"),
                            "series": [{"label": "ground truth", "tum": a.gt, "style": "gt"},
                                       {"label": "estimate", "tum": a.est, "alignment": m.get("alignment")}]})
        s = [{"label": "estimate", "metrics": a.metrics}]
        figures.append({"kind": "re_boxplot", "title": "relative error",
                        "out": os.path.join(a.out, "re_boxplot.png"), "series": s})
        figures.append({"kind": "error_over_time", "title": "error after alignment",
                        "out": os.path.join(a.out, "error_over_time.png"), "series": s})
    else:
        ap.error("give a SPEC.json, or --metrics and --out")
    failed = 0
    for f in figures:
        try:
            make(f)
        except Exception as e:  # one bad figure must not cost the others
            failed += 1
            print("plots.py: %s (%s): %s" % (f.get("id", f["kind"]), f["out"], e), file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
