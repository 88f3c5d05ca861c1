#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds (Release) and runs the main job:
# renders the demo scenario (about 25 s of the garage at 640x400) into a dataset, runs ViLiVO in
# its three modes and the odometry alone, evaluates them against the exact poses and writes the
# dashboard. Everything lands in out/demo/ (override with VILIVO_DEMO_OUT). Run again, it
# resumes the render where it stopped and adds a new run to the results.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/build.sh build
out="${VILIVO_DEMO_OUT:-out/demo}"
vilivo=./build/bin/vilivo
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
run="$(date -u +%Y%m%dT%H%M%SZ)-$commit"

$vilivo calib check scenes/rigs/default-640x400.yaml
$vilivo scenario show scenes/scenarios/demo-garage.yaml
$vilivo scene preview scenes/scenarios/demo-garage.yaml -o "$out/preview.png"
echo "== rendering the demo scenario into $out/dataset"
$vilivo sim scenes/scenarios/demo-garage.yaml -o "$out/dataset"
echo "== ViLiVO: scan-only, feature-only, scan+feature, and the odometry alone"
$vilivo experiment "$out/dataset" --name demo-garage -o "$out/results" --commit "$commit" --run "$run"
echo "== front end of frame 300 (surround view, free space, scan, features), shown in the dashboard"
$vilivo frontend "$out/dataset" --frame 300 --segmenter noisy -o "$out/frontend" >/dev/null
mkdir -p "$out/results/demo-garage/scan+feature/$run/inspect"
cp "$out"/frontend/*.png "$out/preview.png" "$out/results/demo-garage/scan+feature/$run/inspect/"
$vilivo dashboard "$out/results" -o "$out/dashboard.html" --title "ViLiVO demo: garage, 640x400"
echo
echo "demo done in $(( $(date +%s) - start )) s:"
echo "  dataset    $out/dataset        (docs/dataset-format.md)"
echo "  results    $out/results/demo-garage/<mode>/<run>/  (trajectory.tum, metrics.json, diagnostics.csv)"
echo "  front end  $out/frontend/"
echo "  preview    $out/preview.png   (the scenario from above)"
echo "  dashboard  $out/dashboard.html"
