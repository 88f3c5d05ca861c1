#!/usr/bin/env bash
# The benchmark suite, in one command: render frames/s (640x400 and 1280x800), dataset write
# frames/s, the odometry's time per frame by stage (median and p99), the scan matcher's time per
# match, and the wall time of the last paper reproduction. Figures are medians of repetitions on
# this machine; quote them with the machine (docs/benchmarks.md).
#
#   bash scripts/bench.sh            # about 5 minutes on 2 cores
#   VILIVO_BENCH_REPS=5 bash scripts/bench.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build -DVILIVO_BUILD_BENCHMARKS=ON
reps="${VILIVO_BENCH_REPS:-3}"
gb=(--benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true --benchmark_counters_tabular=true)
out="${VILIVO_BENCH_OUT:-out/bench}"
mkdir -p "$out"

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d)"
echo "== renderer (four cameras, labels, free space; 2 threads = all cores here)"
./build/sim/vilivo_sim_bench --benchmark_filter='BM_Render|BM_Bvh|BM_OsMesa640x400' "${gb[@]}"
echo "== dataset writer (render + encode + write, outdoor-park)"
./build/sim/vilivo_writer_bench "${gb[@]}"
echo "== scan matcher (PL-ICP, 360-ray scans)"
./build/vilivo/backend/vilivo_backend_bench "${gb[@]}"
echo "== front end pieces"
./build/vilivo/frontend/vilivo_frontend_bench "${gb[@]}"
echo "== the odometry per frame on one core, frames in memory (e2e garage at 640x400; the counters are over all frames)"
taskset -c 0 ./build/eval/vilivo_odometry_bench --benchmark_counters_tabular=true
echo "== the same, fused mode, on each SIMD target this CPU has (docs/simd.md; the same bytes on each)"
for t in avx3 avx2 sse4 neon scalar; do
  VILIVO_SIMD_TARGET="$t" taskset -c 0 ./build/eval/vilivo_odometry_bench --benchmark_filter=fused \
    --benchmark_counters_tabular=true 2>/dev/null | grep -E 'BM_|simd_target' || echo "$t: not on this CPU"
done

echo "== the odometry per frame, by stage (e2e garage sequence at 640x400, all modes, one pass)"
./build/bin/vilivo experiment tests/data/e2e/garage-10s.yaml -o "$out/results" --run bench >/dev/null
./build/bin/vilivo sim tests/data/e2e/garage-10s.yaml -o "$out/garage-dataset" >/dev/null
./build/bin/vilivo experiment "$out/garage-dataset" -o "$out/results" --name e2e-garage-dataset --run bench >/dev/null
/usr/bin/python3 - "$out/results" <<'PY'
import csv, sys, pathlib
root = pathlib.Path(sys.argv[1])
def pct(v, q):
    v = sorted(v); i = min(len(v) - 1, max(0, round(q * (len(v) - 1)))); return v[i]
for scen, what in (("e2e-garage", "streamed (rendering in t_read_ms)"),
                   ("e2e-garage-dataset", "from the dataset on disk (PNG decoding in t_read_ms)")):
    print(f"-- {scen}: {what}")
    for mode in ("scan-only", "feature-only", "scan+feature"):
        rows = list(csv.DictReader(open(root / scen / mode / "bench" / "diagnostics.csv")))
        cols = [c for c in rows[0] if c.startswith("t_")]
        cells = []
        for c in cols:
            v = [float(r[c]) for r in rows]
            if max(v) == 0: continue
            cells.append(f"{c[2:-3]} {pct(v, .5):.2f}/{pct(v, .99):.2f}")
        print(f"   {mode:13s} ms median/p99: " + ", ".join(cells))
PY

echo "== paper reproduction (bash scripts/reproduce-paper.sh)"
if [ -f out/paper/wall-times.txt ]; then
  awk '{ s += $2; printf "   %-20s %6d s\n", $1, $2 } END { printf "   %-20s %6d s\n", "total", s }' out/paper/wall-times.txt
else
  echo "   not run here yet"
fi
