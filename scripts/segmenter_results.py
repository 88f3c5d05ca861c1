#!/usr/bin/python3
"""Writes docs/segmenters.md: the odometry with the ground-truth, noisy (fitted and harsh noise) and
onnx segmenters side by side, the odometry error as a function of the segmentation IoU, and the
noise model's fit to the network (`vilivo segmenter fit`'s output, --fit).

Reads the results tree of scripts/segmenter-study.sh: RESULTS/<scenario>.<segmenter>/<mode>/<run>/
with run.json (segmenter, segmentation_iou_mean) and metrics.json (summary.re_trans_perc_mean).

  /usr/bin/python3 scripts/segmenter_results.py RESULTS --run RUN -o docs/segmenters.md \
      --figures docs/segmenters
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SEGMENTERS = ["ground-truth", "noisy", "noisy-harsh", "onnx"]
MODES = ["scan-only", "feature-only", "scan+feature"]
MARKERS = {"ground-truth": "o", "noisy": "s", "noisy-harsh": "D", "onnx": "^"}
COLOURS = {"scan-only": "#d62728", "feature-only": "#1f77b4", "scan+feature": "#2ca02c", "odometry": "#7f7f7f"}


def read_json(path):
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("%s: malformed JSON: %s" % (path, e))
    if not isinstance(d, dict):
        sys.exit("%s: expected a JSON object" % path)
    return d


def load(root, run):
    """{(scenario, segmenter, mode): {"iou": float or None, "re": float or None, "frames": int}}"""
    rows = {}
    if not os.path.isdir(root):
        sys.exit("%s: expected a results folder" % root)
    for entry in sorted(os.listdir(root)):
        if "." not in entry:
            continue
        scenario, segmenter = entry.rsplit(".", 1)
        for mode in os.listdir(os.path.join(root, entry)):
            d = os.path.join(root, entry, mode, run)
            if not os.path.isfile(os.path.join(d, "metrics.json")):
                continue
            info = read_json(os.path.join(d, "run.json"))
            metrics = read_json(os.path.join(d, "metrics.json"))
            rows[(scenario, segmenter, mode)] = {
                "iou": info.get("segmentation_iou_labels_mean"),
                "iou_exact": info.get("segmentation_iou_mean"),
                "re": metrics.get("summary", {}).get("re_trans_perc_mean"),
                "frames": info.get("frames"),
            }
    if not rows:
        sys.exit("%s: no runs named %s" % (root, run))
    return rows


def fmt(v, digits=2):
    return "—" if v is None else ("%.*f" % (digits, v))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--run", required=True)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--figures", required=True)
    ap.add_argument("--title", default="ViLiVO with a learned segmenter")
    ap.add_argument("--notes", default="", help="a markdown paragraph on how the study was run")
    ap.add_argument("--findings", default="", help="a markdown file appended after the figure")
    ap.add_argument("--fit", default="", help="`vilivo segmenter fit`'s output, shown under its own heading")
    ap.add_argument("--fit-notes", default="", help="a markdown paragraph on how the fit was run")
    a = ap.parse_args()
    rows = load(a.results, a.run)
    scenarios = sorted({k[0] for k in rows})

    os.makedirs(a.figures, exist_ok=True)
    fig, axes = plt.subplots(1, len(MODES), figsize=(4.2 * len(MODES), 3.6), sharey=False)
    for ax, mode in zip(axes, MODES):
        for (scenario, segmenter, m), r in rows.items():
            if m != mode or r["iou"] is None or r["re"] is None:
                continue
            ax.scatter(r["iou"], r["re"], marker=MARKERS.get(segmenter, "x"), color=COLOURS[mode], s=36)
            ax.annotate(scenario, (r["iou"], r["re"]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        for scenario in scenarios:
            pts = sorted((rows[(scenario, s, mode)]["iou"], rows[(scenario, s, mode)]["re"]) for s in SEGMENTERS
                         if (scenario, s, mode) in rows and rows[(scenario, s, mode)]["iou"] is not None
                         and rows[(scenario, s, mode)]["re"] is not None)
            if len(pts) > 1:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color=COLOURS[mode], alpha=0.35, lw=1)
        ax.set_title(mode)
        ax.set_xlabel("segmentation IoU (mean, vs the carried labels)")
        ax.set_ylabel("RE translation (%)")
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker=MARKERS[s], ls="", color="k", label=s) for s in SEGMENTERS]
    axes[-1].legend(handles=handles, fontsize=7, loc="upper right")
    fig.tight_layout()
    fig_path = os.path.join(a.figures, "re-vs-iou.png")
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)

    out = ["# " + a.title, ""]
    if a.notes:
        out += [a.notes, ""]
    out += ["The same frames of each scenario with four free-space segmenters: `ground-truth` (the rendered "
            "labels carried into the surround view), `noisy` (that plus the scenario's modelled CNN errors: the "
            "`fitted` preset, [fitted to the network](#the-noise-models-fit)), `noisy-harsh` (the same model with "
            "the `harsh` preset, the values before the fit) and "
            "`onnx` (the shipped network, vilivo/frontend/models/free-space-small.onnx, trained on other scenes). "
            "IoU is the pipeline's per-frame IoU of free space, averaged over the frames: against the labels carried "
            "into the surround view (what a perfect segmenter outputs: the segmenter's own error; the figure's axis) "
            "and against the renderer's exact free space (which also counts the smear of everything standing on the "
            "ground, the same for every segmenter). RE is the mean over the lengths of the translation Relative "
            "Error. The odometry (CAN dead reckoning) needs no segmenter.", ""]
    out += ["| scenario | segmenter | IoU labels | IoU exact | " + " | ".join("RE %s (%%)" % m for m in MODES)
            + " | RE odometry (%) |",
            "|---|---|---|---|" + "---|" * len(MODES) + "---|"]
    for scenario in scenarios:
        for s in SEGMENTERS:
            if not any((scenario, s, m) in rows for m in MODES):
                continue
            iou = next((rows[(scenario, s, m)]["iou"] for m in MODES if (scenario, s, m) in rows), None)
            iou_x = next((rows[(scenario, s, m)]["iou_exact"] for m in MODES if (scenario, s, m) in rows), None)
            res = [fmt(rows.get((scenario, s, m), {}).get("re")) for m in MODES]
            odo = fmt(rows.get((scenario, s, "odometry"), {}).get("re"))
            out.append("| %s | `%s` | %s | %s | %s | %s |" % (scenario, s, fmt(iou, 3), fmt(iou_x, 3), " | ".join(res), odo))
    out += ["", "![RE against segmentation IoU](%s)" % os.path.relpath(fig_path, os.path.dirname(a.output) or "."), ""]
    if a.fit:
        with open(a.fit) as f:
            fit = f.read().rstrip()
        yaml, _, table = fit.partition("\n\n")
        if not yaml.startswith("segmentation_noise:") or not table.lstrip().startswith("|"):
            sys.exit("%s: expected `vilivo segmenter fit`'s output (the YAML block, a blank line, the table)" % a.fit)
        out += ["## The noise model's fit", ""]
        if a.fit_notes:
            out += [a.fit_notes, ""]
        out += ["The fitted values (the `fitted` preset, sim/trajectory/scenario.cc):", "", "```yaml", yaml, "```", "",
                "The network's errors, the model's with the fitted values and with the harsh preset, measured the "
                "same way on the same label masks (eval/experiment/segmentation_errors.h; px of the surround view, "
                "0.0398 m; range from the view's centre; the cap on |d| is 12 px):", "", table.strip(), ""]
    if a.findings:
        with open(a.findings) as f:
            out += [f.read().rstrip(), ""]
    with open(a.output + ".tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(a.output + ".tmp", a.output)
    print(a.output)


if __name__ == "__main__":
    main()
