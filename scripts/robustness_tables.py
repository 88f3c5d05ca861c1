#!/usr/bin/python3
"""The robustness sweeps of a results tree as Markdown tables (docs/robustness.md).

  /usr/bin/python3 scripts/robustness_tables.py RESULTS

One table a swept scenario and field: a row a mode, a column a value, each cell the RE translation
mean (%) over the seeds with its 95 % half-width, the RE rotation mean (deg/m) and the share of
frames on the odometry; the runs are the sweep's points (run.json "sweep"), their seeds the runs
named <group>.s<seed>.
"""
import json
import os
import re
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from merge_cells import interval  # noqa: E402  the workflow's mean and 95 % half-width over seeds


def main(root):
    cells = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))  # (scenario, field) -> mode -> value -> runs
    for scenario in sorted(os.listdir(root)):
        for mode in sorted(os.listdir(os.path.join(root, scenario))):
            mdir = os.path.join(root, scenario, mode)
            if not os.path.isdir(mdir):
                continue
            for run in sorted(os.listdir(mdir)):
                rdir = os.path.join(mdir, run)
                try:
                    r = json.load(open(os.path.join(rdir, "run.json")))
                    m = json.load(open(os.path.join(rdir, "metrics.json")))
                except (OSError, ValueError):
                    continue
                if "sweep" not in r or not re.search(r"\.s\d+$", run):
                    continue
                sw = r["sweep"]
                re_t = m["summary"]["re_trans_perc_mean"]
                re_r = m["summary"]["re_rot_deg_per_m_mean"]
                fb = r.get("odometry_fallbacks", 0) / max(1, r.get("frames", 1))
                cells[(sw["scenario"], sw["field"])][mode][sw["value"]].append((re_t, re_r, fb))
    for (scenario, field), modes in sorted(cells.items()):
        values = sorted({v for runs in modes.values() for v in runs})
        seeds = max(len(x) for runs in modes.values() for x in runs.values())
        print("### %s: `%s` (%d seeds)\n" % (scenario, field, seeds))
        print("| mode | " + " | ".join("%g" % v for v in values) + " |")
        print("|---|" + "---:|" * len(values))
        for mode in ("scan-only", "feature-only", "scan+feature", "odometry"):
            if mode not in modes:
                continue
            row = []
            for v in values:
                runs = modes[mode].get(v, [])
                if not runs:
                    row.append("–")
                    continue
                (re_mean, re_half, _), (rot_mean, _, _), (fb_mean, _, _) = (
                    interval([x[i] for x in runs]) for i in range(3))
                half = "" if re_half is None else " ± %.2f" % re_half
                cell = "%.2f%s %% / %.4f" % (re_mean, half, rot_mean)
                if mode != "odometry":
                    cell += " / %.0f %%" % (100 * fb_mean)
                row.append(cell)
            print("| %s | %s |" % (mode, " | ".join(row)))
        print("\nEach cell: RE translation mean (%, ± the 95 % half-width over the seeds) / RE rotation "
              "mean (deg/m) / frames on the odometry.\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
