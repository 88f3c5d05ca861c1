#!/usr/bin/env bash
# The odometry with the ground-truth, noisy and onnx segmenters side by side, and its error as a
# function of the segmentation IoU: runs `vilivo experiment` on each scenario with each segmenter
# (same frames, rendered on the fly), then writes docs/segmenters.md and its figure, and the
# dashboard (the segmenter and the IoU are columns there; scenario folders <scenario>.<segmenter>).
#
#   bash scripts/segmenter-study.sh                                  # about 30 min on 2 cores
#   VILIVO_STUDY_SCENARIOS="fig8-scan-poor" VILIVO_STUDY_FRAMES=0:200 bash scripts/segmenter-study.sh
#
# Resumable like scripts/reproduce-paper.sh: a scenario and segmenter whose runs have their
# metrics are not run again. Outputs: out/segmenters/ and docs/segmenters.md + docs/segmenters/.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/build.sh build >/dev/null
out="${VILIVO_STUDY_OUT:-out/segmenters}"
docs="${VILIVO_STUDY_DOCS:-docs}"
scenarios="${VILIVO_STUDY_SCENARIOS:-fig8-scan-poor fig8-feature-poor outdoor-park indoor-park}"
frames="${VILIVO_STUDY_FRAMES:-0:750}"
resolution="${VILIVO_STUDY_RESOLUTION:-}"
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then commit="$commit-dirty"; fi
run="${VILIVO_STUDY_RUN:-study-$commit${resolution:+-$resolution}${frames:+-frames${frames/:/-}}}"
mkdir -p "$out"
vilivo="$out/vilivo-$commit"
cp build/bin/vilivo "$vilivo"

for s in $scenarios; do
  for seg in ground-truth noisy onnx; do
    if [ -f "$out/results/$s.$seg/scan+feature/$run/metrics.json" ]; then
      echo "== $s ($seg): already in run $run"
      continue
    fi
    echo "== $s ($seg)"
    $vilivo experiment "scenes/scenarios/$s.yaml" -o "$out/results" --name "$s.$seg" --segmenter "$seg" \
      --run "$run" --commit "$commit" ${frames:+--frames "$frames"} ${resolution:+--resolution "$resolution"}
  done
done

wall=$(( $(date +%s) - start ))
$vilivo dashboard "$out/results" -o "$out/dashboard.html" --title "ViLiVO: segmenters side by side"
/usr/bin/python3 scripts/segmenter_results.py "$out/results" --run "$run" -o "$docs/segmenters.md" \
  --figures "$docs/segmenters" --findings docs/segmenters-findings.md \
  --notes "Run by \`scripts/segmenter-study.sh\` at commit \`$commit\`: frames ${frames:-all}${resolution:+, cameras at $resolution}, $wall s on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))."
echo "segmenter study done in $wall s: $docs/segmenters.md, $out/dashboard.html"
