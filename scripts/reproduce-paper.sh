#!/usr/bin/env bash
# The paper's experiments reproduced: renders the four Table I scenarios and the two Fig. 8 hard
# cases at full length (frames rendered on the fly and fed to the odometry, no images stored),
# runs scan-only, feature-only, scan+feature and the odometry alone on each, evaluates them and
# writes docs/results.md with its figures, and the dashboard.
#
#   bash scripts/reproduce-paper.sh               # everything (about 2 h on 2 cores at 640x400)
#   VILIVO_PAPER_SCENARIOS="fig8-scan-poor fig8-feature-poor" bash scripts/reproduce-paper.sh
#   VILIVO_PAPER_FRAMES=0:500 bash scripts/reproduce-paper.sh   # a quick look (first 500 frames)
#   VILIVO_PAPER_RESOLUTION=320x200 bash scripts/reproduce-paper.sh  # cameras at a quarter of the pixels
#
# Then scripts/segmenter-study.sh: the odometry with the ground-truth, noisy and onnx segmenters
# side by side -> docs/segmenters.md (VILIVO_PAPER_SEGMENTERS=0 skips it).
#
# Resumable: the run is named after the commit (VILIVO_PAPER_RUN names it otherwise, to resume
# across commits), and a scenario whose four modes already have their metrics in this run is not
# run again. Outputs: out/paper/ (results tree, dashboard, log) and
# docs/results.md + docs/results/*.png (VILIVO_PAPER_DOCS to write them elsewhere).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/build.sh build
out="${VILIVO_PAPER_OUT:-out/paper}"
docs="${VILIVO_PAPER_DOCS:-docs}"
scenarios="${VILIVO_PAPER_SCENARIOS:-fig8-scan-poor fig8-feature-poor outdoor-park indoor-park indoor-navi outdoor-navi}"
frames="${VILIVO_PAPER_FRAMES:-}"
resolution="${VILIVO_PAPER_RESOLUTION:-}"
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then commit="$commit-dirty"; fi
run="${VILIVO_PAPER_RUN:-paper-$commit${resolution:+-$resolution}${frames:+-frames${frames/:/-}}}"
mkdir -p "$out"
# This commit's program, so that a rebuild during the long run cannot mix commits.
vilivo="$out/vilivo-$commit"
cp build/bin/vilivo "$vilivo"

for s in $scenarios; do
  done_modes=0
  for m in scan-only feature-only scan+feature odometry; do
    [ -f "$out/results/$s/$m/$run/metrics.json" ] && done_modes=$((done_modes + 1))
  done
  if [ "$done_modes" -eq 4 ]; then
    echo "== $s: already in run $run"
    continue
  fi
  echo "== $s"
  t0=$(date +%s)
  $vilivo experiment "scenes/scenarios/$s.yaml" -o "$out/results" --run "$run" --commit "$commit" \
    ${frames:+--frames "$frames"} ${resolution:+--resolution "$resolution"}
  echo "$s $(( $(date +%s) - t0 ))" >> "$out/wall-times.txt"
done

wall=$(( $(date +%s) - start ))
$vilivo dashboard "$out/results" -o "$out/dashboard.html" --title "ViLiVO: the paper's experiments"
/usr/bin/python3 scripts/paper_results.py "$out/results" --run "$run" -o "$docs/results.md" \
  --figures "$docs/results" --discussion docs/results-discussion.md --wall-time "$wall" \
  --title "ViLiVO: the paper's experiments reproduced${resolution:+ (cameras at $resolution)}" \
  --machine "$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "paper reproduction done in $wall s: $docs/results.md, $out/dashboard.html"
if [ "${VILIVO_PAPER_SEGMENTERS:-1}" != 0 ]; then
  VILIVO_STUDY_DOCS="$docs" VILIVO_STUDY_RESOLUTION="$resolution" bash scripts/segmenter-study.sh
fi
