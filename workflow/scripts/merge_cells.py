#!/usr/bin/env python3
"""The workflow's merged table: the cells' summaries grouped by every axis but the seed, each metric
as the mean over the seeds with a 95 % confidence interval (Student's t: mean +- t(0.975, n-1) s /
sqrt(n); none for a single seed), as Markdown and as JSON (vilivo-table/1, which
`vilivo dashboard --baseline` reads as a baseline with spreads)."""
import argparse
import json
import math
import os
import sys

METRICS = [("re_trans_perc_mean", "RE trans. (%)", 3), ("re_rot_deg_per_m_mean", "RE rot. (deg/m)", 4),
           ("ate_trans_m_rmse", "ATE trans. (m)", 3), ("ate_rot_deg_rmse", "ATE rot. (deg)", 3),
           ("odometry_fallbacks", "fallbacks", 1), ("frame_ms_median", "ms/frame", 2)]
MODE_ORDER = ["scan-only", "feature-only", "scan+feature", "odometry"]
# t(0.975, df) for df = 1..30; beyond, the normal quantile is within 2 % of it.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042]


def t975(df):
    return T975[df - 1] if df <= len(T975) else 1.960


def interval(values):
    """mean, half-width of the 95 % interval (None for one value), sample std."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, None, None
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, t975(n - 1) * sd / math.sqrt(n), sd


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("cells", nargs="+", help="cell summaries (vilivo-cell/1)")
    ap.add_argument("-o", "--output", required=True, help="Markdown table")
    ap.add_argument("--json", required=True, help="the same as JSON")
    ap.add_argument("--title", default="ViLiVO workflow")
    a = ap.parse_args()
    groups = {}
    for path in a.cells:
        try:
            with open(path) as f:
                cell = json.load(f)
        except (OSError, ValueError) as e:
            sys.exit(f"merge_cells: {path}: {e}")
        if cell.get("schema") != "vilivo-cell/1":
            sys.exit(f"merge_cells: {path}: schema: expected vilivo-cell/1, found {cell.get('schema')!r}")
        axes = dict(cell["axes"])
        seed = axes.pop("seed")
        for folder, entry in cell["modes"].items():
            key = (axes["scenario"], axes["segmenter"], axes["noise_preset"], axes["fusion"], folder)
            groups.setdefault(key, []).append((seed, entry))
    rows = []
    for key in sorted(groups, key=lambda k: (k[:4], MODE_ORDER.index(k[4]) if k[4] in MODE_ORDER else 9)):
        seeds = sorted(groups[key], key=lambda x: x[0])
        row = {"scenario": key[0], "segmenter": key[1], "noise_preset": key[2], "fusion": key[3], "mode": key[4],
               "seeds": [s for s, _ in seeds], "metrics": {}}
        for m, _, _ in METRICS:
            values = [e[m] for _, e in seeds if e.get(m) is not None]
            if not values:
                continue
            mean, half, sd = interval([float(v) for v in values])
            row["metrics"][m] = {"n": len(values), "mean": mean, "ci95_half": half, "std": sd,
                                 "values": values}
        rows.append(row)
    table = {"schema": "vilivo-table/1", "title": a.title, "rows": rows}
    for path in (a.json,):
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(table, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)
    lines = [f"# {a.title}", "",
             "Mean over the seeds, with the 95 % confidence interval of the mean (Student's t) where there "
             "are two or more; `n` seeds.", "",
             "| scenario | segmenter | noise | fusion | mode | n | " + " | ".join(h for _, h, _ in METRICS) + " |",
             "|---|---|---|---|---|---:|" + "---:|" * len(METRICS)]
    for r in rows:
        cells = []
        for m, _, digits in METRICS:
            v = r["metrics"].get(m)
            if v is None:
                cells.append("-")
            elif v["ci95_half"] is None:
                cells.append(f"{v['mean']:.{digits}f}")
            else:
                cells.append(f"{v['mean']:.{digits}f} ± {v['ci95_half']:.{digits}f}")
        lines.append(f"| {r['scenario']} | {r['segmenter']} | {r['noise_preset']} | {r['fusion']} | {r['mode']} | "
                     f"{len(r['seeds'])} | " + " | ".join(cells) + " |")
    tmp = a.output + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
