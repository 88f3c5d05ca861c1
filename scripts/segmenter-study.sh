#!/usr/bin/env bash
# The odometry with the ground-truth, noisy (fitted and harsh presets) and onnx segmenters side by
# side, and its error as a function of the segmentation IoU: fits the noise model to the network
# (`vilivo segmenter fit`), runs `vilivo experiment` on each scenario with each segmenter (same
# frames, rendered on the fly), then writes docs/segmenters.md and its figure, and the dashboard
# (the segmenter and the IoU are columns there; scenario folders <scenario>.<segmenter>).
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

# The noise model's fit to the network, on the frames of the scenes with obstacles.
fit_frames="${VILIVO_STUDY_FIT_FRAMES:-0:800}"
fit="$out/fit-$run.md"
if [ ! -f "$fit" ]; then
  echo "== fit of the noise model to the network (frames $fit_frames)"
  t0=$(date +%s)
  $vilivo segmenter fit scenes/scenarios/{outdoor-park,indoor-park,outdoor-navi,indoor-navi,fig8-feature-poor}.yaml \
    --frames "$fit_frames" ${resolution:+--resolution "$resolution"} -o "$out/fit-$run.json" > "$fit.tmp"
  mv "$fit.tmp" "$fit"
  echo "$(( $(date +%s) - t0 ))" > "$fit.seconds"
fi

for s in $scenarios; do
  for seg in ground-truth noisy noisy-harsh onnx; do
    if [ -f "$out/results/$s.$seg/scan+feature/$run/metrics.json" ]; then
      echo "== $s ($seg): already in run $run"
      continue
    fi
    echo "== $s ($seg)"
    if [ "$seg" = noisy-harsh ]; then how=(--segmenter noisy --noise-preset harsh); else how=(--segmenter "$seg"); fi
    $vilivo experiment "scenes/scenarios/$s.yaml" -o "$out/results" --name "$s.$seg" "${how[@]}" \
      --run "$run" --commit "$commit" ${frames:+--frames "$frames"} ${resolution:+--resolution "$resolution"}
  done
done

wall=$(( $(date +%s) - start ))
$vilivo dashboard "$out/results" -o "$out/dashboard.html" --title "ViLiVO: segmenters side by side"
/usr/bin/python3 scripts/segmenter_results.py "$out/results" --run "$run" -o "$docs/segmenters.md" \
  --figures "$docs/segmenters" --findings docs/segmenters-findings.md --fit "$fit" \
  --fit-notes "\`vilivo segmenter fit\` on frames $fit_frames of outdoor-park, indoor-park, outdoor-navi, indoor-navi and fig8-feature-poor${resolution:+ (cameras at $resolution)}, 8 rounds from the harsh preset, $(cat "$fit.seconds") s." \
  --notes "Run by \`scripts/segmenter-study.sh\` at commit \`$commit\`: frames ${frames:-all}${resolution:+, cameras at $resolution}, $wall s on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))."
echo "segmenter study done in $wall s: $docs/segmenters.md, $out/dashboard.html"
