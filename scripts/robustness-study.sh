#!/usr/bin/env bash
# The robustness sweeps of docs/robustness.md: the modes of `vilivo experiment` at each magnitude of
# a perturbation (docs/scenario-format.md#perturbations), over seeds, then the dashboard's
# robustness curves and the tables.
#
#   bash scripts/robustness-study.sh             # outdoor-park at 320x200, 3 seeds: about 60 min on 2 cores
#   VILIVO_STUDY_SEEDS="1" VILIVO_STUDY_SCENARIO=demo-garage bash scripts/robustness-study.sh
#
# Resumable: a sweep whose last point has its metrics for a seed is not run again. Outputs:
# out/robustness/ (the results tree, the dashboard) and docs/robustness/ (the curves, tables.md).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh
bash scripts/build.sh build >/dev/null
out="${VILIVO_STUDY_OUT:-out/robustness}"
docs="${VILIVO_STUDY_DOCS:-docs/robustness}"
scenario="${VILIVO_STUDY_SCENARIO:-outdoor-park}"
seeds="${VILIVO_STUDY_SEEDS:-1 2 3}"
resolution="${VILIVO_STUDY_RESOLUTION:-320x200}"
sweeps="${VILIVO_STUDY_SWEEPS:-perturbations.camera_mount.front.yaw_deg=0:2:5 perturbations.dropouts.rate=0:0.2:5}"
commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
mkdir -p "$out" "$docs"
vilivo="$out/vilivo-$commit"
cp build/bin/vilivo "$vilivo"
export VILIVO_COMMIT="$commit"
for seed in $seeds; do
  for sweep in $sweeps; do
    field=${sweep%=*}
    last=$(/usr/bin/python3 -c "import sys; a,b,n=sys.argv[1].split(':'); print('%g' % float(b))" "${sweep#*=}")
    if [ -f "$out/results/$scenario+${field//[\[\]]/_}_$last/scan+feature/sweep.s$seed/metrics.json" ]; then
      echo "$scenario $field seed $seed: done"
      continue
    fi
    echo "$scenario $field seed $seed"
    "$vilivo" experiment "scenes/scenarios/$scenario.yaml" --resolution "$resolution" -o "$out/results" \
      --run "sweep.s$seed" --seed "$seed" --sweep "$sweep" > "$out/$scenario.${field}.s$seed.log" 2>&1
  done
done
"$vilivo" dashboard "$out/results" -o "$out/dashboard.html" --figures "$out/figures" --title "ViLiVO robustness" >/dev/null
cp "$out"/figures/robust_*.png "$docs"/
/usr/bin/python3 scripts/robustness_tables.py "$out/results" > "$docs/tables.md"
echo "robustness study: $(( $(date +%s) - start )) s; $out/dashboard.html, $docs/"
