#!/usr/bin/env bash
# The paper's experiments reproduced, through the workflow's `paper` target (workflow/Snakefile,
# docs/workflow.md): the four Table I scenarios and the two Fig. 8 hard cases at full length
# (frames rendered on the fly and fed to the odometry, no images stored), three seeds each,
# scan-only, feature-only, scan+feature and the odometry alone, evaluated, merged into means with
# 95 % intervals, and docs/results.md with its figures, and the dashboard.
#
#   bash scripts/reproduce-paper.sh               # everything (the rig's 640x400, 3 seeds)
#   VILIVO_PAPER_SCENARIOS="fig8-scan-poor fig8-feature-poor" bash scripts/reproduce-paper.sh
#   VILIVO_PAPER_FRAMES=0:500 bash scripts/reproduce-paper.sh   # a quick look (first 500 frames)
#   VILIVO_PAPER_RESOLUTION=320x200 bash scripts/reproduce-paper.sh  # cameras at a quarter of the pixels
#   VILIVO_PAPER_SEEDS="1" bash scripts/reproduce-paper.sh           # one seed (no intervals)
#
# Then scripts/segmenter-study.sh: the odometry with the ground-truth, noisy and onnx segmenters
# side by side -> docs/segmenters.md (VILIVO_PAPER_SEGMENTERS=0 skips it).
#
# Resumable: Snakemake runs only the cells whose summaries are missing or older than the program
# (a rebuilt vilivo reruns them). Outputs: out/workflow/paper/ (VILIVO_PAPER_OUT: results tree,
# cells, logs, table.md, dashboard.html) and docs/results.md + docs/results/*.png
# (VILIVO_PAPER_DOCS to write them elsewhere). VILIVO_PAPER_CORES (default: all) caps the cores.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/build.sh build
overrides=$(mktemp "${TMPDIR:-/tmp}/vilivo-paper.XXXXXX.yaml")
trap 'rm -f "$overrides"' EXIT
study=""
[ -n "${VILIVO_PAPER_RESOLUTION+x}" ] && study+="    resolution: \"${VILIVO_PAPER_RESOLUTION}\""$'\n'
[ -n "${VILIVO_PAPER_FRAMES+x}" ] && study+="    frames: \"${VILIVO_PAPER_FRAMES}\""$'\n'
axes=""
[ -n "${VILIVO_PAPER_SCENARIOS:-}" ] && axes+="      scenario: [$(echo $VILIVO_PAPER_SCENARIOS | sed 's/ /, /g')]"$'\n'
[ -n "${VILIVO_PAPER_SEEDS:-}" ] && axes+="      seed: [$(echo $VILIVO_PAPER_SEEDS | sed 's/ /, /g')]"$'\n'
[ -n "$axes" ] && study+="    axes:"$'\n'"$axes"
{
  echo "out: ${VILIVO_PAPER_OUT:-out/workflow}"
  echo "paper_docs: ${VILIVO_PAPER_DOCS:-docs}"
  if [ -n "$study" ]; then
    echo "studies:"
    echo "  paper:"
    printf '%s' "$study"
  fi
} > "$overrides"
snakemake paper --profile workflow/profiles/local --cores "${VILIVO_PAPER_CORES:-$(nproc)}" --configfile \
  workflow/config/studies.yaml "$overrides"
echo "paper reproduction done in $(( $(date +%s) - start )) s: ${VILIVO_PAPER_DOCS:-docs}/results.md," \
  "${VILIVO_PAPER_OUT:-out/workflow}/paper/dashboard.html"
if [ "${VILIVO_PAPER_SEGMENTERS:-1}" != 0 ]; then
  VILIVO_STUDY_DOCS="${VILIVO_PAPER_DOCS:-docs}" VILIVO_STUDY_RESOLUTION="${VILIVO_PAPER_RESOLUTION:-}" \
    bash scripts/segmenter-study.sh
fi
