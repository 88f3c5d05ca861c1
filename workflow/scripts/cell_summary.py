#!/usr/bin/env python3
"""One cell of the workflow's matrix, summarised: the cell's axes and, per mode, the metrics of its
run in the results tree (summary of metrics.json, the run.json counts). Written atomically."""
import argparse
import json
import os
import sys

METRICS = ["re_trans_perc_mean", "re_rot_deg_per_m_mean", "ate_trans_m_rmse", "ate_rot_deg_rmse"]
RUN_FIELDS = ["frames", "keyframes", "odometry_fallbacks", "frame_ms_median", "segmentation_iou_mean",
              "segmentation_iou_labels_mean", "commit"]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--results", required=True, help="the results tree")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--run", required=True)
    ap.add_argument("--folders", nargs="+", required=True, help="the mode folders (scan-only, ...)")
    ap.add_argument("--axis", action="append", default=[], help="NAME=VALUE, the cell's place in the matrix")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    axes = {}
    for kv in a.axis:
        if "=" not in kv:
            sys.exit(f"cell_summary: --axis {kv}: expected NAME=VALUE")
        k, v = kv.split("=", 1)
        axes[k] = int(v) if k == "seed" else v
    cell = {"schema": "vilivo-cell/1", "axes": axes, "run": a.run, "modes": {}}
    for folder in a.folders:
        d = os.path.join(a.results, a.scenario, folder, a.run)
        try:
            with open(os.path.join(d, "metrics.json")) as f:
                metrics = json.load(f)
            with open(os.path.join(d, "run.json")) as f:
                run = json.load(f)
        except (OSError, ValueError) as e:
            sys.exit(f"cell_summary: {d}: {e}")
        summary = metrics.get("summary", {})
        missing = [m for m in METRICS if m not in summary]
        if missing:
            sys.exit(f"cell_summary: {d}/metrics.json: summary lacks {', '.join(missing)}")
        entry = {m: summary[m] for m in METRICS}
        entry.update({k: run[k] for k in RUN_FIELDS if k in run})
        cell["modes"][folder] = entry
    tmp = a.output + ".tmp"
    os.makedirs(os.path.dirname(a.output) or ".", exist_ok=True)
    with open(tmp, "w") as f:
        json.dump(cell, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
