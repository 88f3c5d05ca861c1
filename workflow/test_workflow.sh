#!/usr/bin/env bash
# The workflow end to end (ctest Workflow.*): the `ci` study (2 scenarios x 2 seeds, 40 frames at
# 320x200) through Snakemake, its merged table and dashboard checked; resumed, nothing runs again;
# one cell removed and rerun alone gives the same bytes; the Slurm and Kubernetes profiles' dry runs
# of the paper study pass (Kubernetes against a local empty S3 stub).
#   workflow/test_workflow.sh VILIVO_BINARY [all|profiles]
# Exits 77 (skipped) when snakemake is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
vilivo="$1"
what="${2:-all}"
if ! command -v snakemake >/dev/null 2>&1; then
  echo "snakemake is not installed (scripts/install-deps.sh installs it): skipped"
  exit 77
fi
fail() { echo "FAIL: $*" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/vilivo-workflow-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
# Snakemake keeps its bookkeeping in .snakemake/ of the working directory: one of its own.
ln -s "$PWD/workflow" "$PWD/scenes" "$PWD/scripts" "$work/"
cd "$work"

if [ "$what" = profiles ]; then
  snakemake paper -n --profile workflow/profiles/slurm --config vilivo="$vilivo" out=out > slurm.txt 2>&1 ||
    { cat slurm.txt; fail "the Slurm profile's dry run"; }
  grep -q "cell *18" slurm.txt || { cat slurm.txt; fail "the paper study is not 18 cells"; }
  # The Kubernetes profile's dry run: its S3 remote answered by an empty stub endpoint on localhost
  # (workflow/scripts/s3_stub.py); the program and the scenes from this checkout (the image's
  # /vilivo paths do not exist here).
  python3 workflow/scripts/s3_stub.py > s3.port &
  stub=$!
  for _ in $(seq 50); do [ -s s3.port ] && break; sleep 0.1; done
  AWS_ACCESS_KEY_ID=test AWS_SECRET_ACCESS_KEY=test AWS_DEFAULT_REGION=us-east-1 \
    snakemake paper -n -p --profile workflow/profiles/kubernetes \
    --config vilivo="$vilivo" source_root=. s3_endpoint="http://127.0.0.1:$(cat s3.port)" > k8s.txt 2>&1 ||
    { kill $stub; cat k8s.txt; fail "the Kubernetes profile's dry run"; }
  kill $stub
  grep -q "cell *18" k8s.txt || { cat k8s.txt; fail "the Kubernetes dry run of the paper study is not 18 cells"; }
  grep -q "cells/outdoor-park/noisy.fitted.information.s1.json" k8s.txt && grep -q "vilivo-results/workflow/" k8s.txt ||
    { cat k8s.txt; fail "the Kubernetes dry run does not put the cells in the bucket"; }
  echo "profiles ok"
  exit 0
fi

run() { snakemake "$@" --profile workflow/profiles/local --config vilivo="$vilivo" out=out; }
run --cores 2 ci > run1.txt 2>&1 || { cat run1.txt; tail -20 out/ci/logs/*.log; fail "the ci study"; }
table=out/ci/table.md
[ -f "$table" ] || fail "no $table"
rows=$(grep -c "^| \(outdoor\|indoor\)-park | noisy | fitted | information |" "$table" || true)
[ "$rows" -eq 4 ] || { cat "$table"; fail "expected 4 rows (2 scenarios x 2 modes), found $rows"; }
grep -q "| 2 | [0-9.]* ± [0-9.]* |" "$table" || { cat "$table"; fail "no mean ± interval over 2 seeds"; }
grep -q "2 seeds: mean" out/ci/dashboard.html || fail "the dashboard shows no seed groups"
python3 -c "
import json, sys
t = json.load(open('out/ci/table.json'))
assert t['schema'] == 'vilivo-table/1', t['schema']
for r in t['rows']:
    m = r['metrics']['re_trans_perc_mean']
    assert m['n'] == 2 and m['ci95_half'] is not None and len(m['values']) == 2, r
    assert r['seeds'] == [1, 2], r
" || fail "table.json"
# The two seeds differ (the seed reaches the CAN noise): the odometry's RE is not the same twice.
python3 -c "
import json
t = json.load(open('out/ci/table.json'))
odo = [r for r in t['rows'] if r['mode'] == 'odometry']
assert all(len(set(r['metrics']['re_trans_perc_mean']['values'])) == 2 for r in odo), odo
" || fail "the seeds gave the same odometry"
# Resumed: nothing to do.
run --cores 2 -n ci > run2.txt 2>&1 || { cat run2.txt; fail "the dry run after the study"; }
grep -q "Nothing to be done" run2.txt || { cat run2.txt; fail "a finished study would run again"; }
# One cell removed and rerun alone, on one core: the same trajectory bytes as in the full run.
traj=out/ci/results/indoor-park/feature-only/noisy.fitted.information.s2/trajectory.tum
cell=out/ci/cells/indoor-park/noisy.fitted.information.s2.json
cp "$traj" first.tum
cp "$cell" first.json
rm -r "$cell" out/ci/trees/indoor-park.noisy.fitted.information.s2
run --cores 1 "$cell" > run3.txt 2>&1 || { cat run3.txt; fail "the rerun"; }
grep -q "cell *1" run3.txt || { cat run3.txt; fail "expected one cell to rerun"; }
cmp -s first.tum "$traj" || fail "the rerun cell's trajectory differs"
python3 -c "
import json, sys
a, b = json.load(open('first.json')), json.load(open(sys.argv[1]))
for m in a['modes']:
    for k in ('re_trans_perc_mean', 're_rot_deg_per_m_mean', 'ate_trans_m_rmse', 'ate_rot_deg_rmse', 'keyframes'):
        assert a['modes'][m][k] == b['modes'][m][k], (m, k)
" "$cell" || fail "the rerun cell's metrics differ"
echo "workflow ok: $(grep -c . "$table") table lines"
