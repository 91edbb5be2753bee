#!/usr/bin/env bash
# Runs every bench_* program in BUILD_DIR with repetitions and prints the median real and CPU time
# of each benchmark. Benchmarks named BM_<Library>_<Task> are compared per task: for every task that
# has a BM_Orthoset_<Task>, the ratio peer / Orthoset of the median CPU times is printed (> 1: Orthoset
# is faster). JSON results are kept in $ORTHOSET_BENCH_OUT (default: a temporary folder, printed).
# Usage: scripts/run-benchmarks.sh BUILD_DIR [REPETITIONS]   (default 5, or $ORTHOSET_BENCH_REPETITIONS)
set -euo pipefail
build_dir=${1:?usage: run-benchmarks.sh BUILD_DIR [REPETITIONS]}
reps=${2:-${ORTHOSET_BENCH_REPETITIONS:-5}}
out=${ORTHOSET_BENCH_OUT:-$(mktemp -d "${TMPDIR:-/tmp}/orthoset-bench.XXXXXX")}
mkdir -p "$out"

shopt -s nullglob
benches=("$build_dir"/bench_*)
if [ ${#benches[@]} -eq 0 ]; then
  echo "run-benchmarks.sh: no bench_* programs in $build_dir" >&2
  exit 1
fi
status=0
for bin in "${benches[@]}"; do
  [ -x "$bin" ] && [ -f "$bin" ] || continue
  name=$(basename "$bin")
  echo "== $name ($reps repetitions)"
  if ! "$bin" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
      --benchmark_out="$out/$name.json" --benchmark_out_format=json >"$out/$name.log" 2>&1; then
    echo "   FAILED: see $out/$name.log" >&2
    status=1
  fi
done

python3 - "$out" <<'PY'
import json, pathlib, re, sys
out = pathlib.Path(sys.argv[1])
rows = {}
for f in sorted(out.glob("*.json")):
    data = json.loads(f.read_text())
    for b in data.get("benchmarks", []):
        # The median with repetitions; the single run without.
        if b.get("error_occurred") or b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = re.sub(r"/(process_time|real_time)$", "", b.get("run_name", b["name"]))
        if b.get("run_type") != "aggregate" and name in rows:
            continue
        counters = {k: v for k, v in b.items() if k in ("vertices", "faces", "items_per_second")}
        rows[name] = (f.stem, b["real_time"], b["cpu_time"], b["time_unit"], counters)
print(f"\n{'benchmark':48} {'median real':>14} {'median CPU':>14}  counters")
for name, (prog, real, cpu, unit, counters) in rows.items():
    extra = " ".join(f"{k}={v:.6g}" for k, v in counters.items())
    print(f"{name:48} {real:11.2f} {unit:2} {cpu:11.2f} {unit:2}  {extra}")
tasks = {}
for name, row in rows.items():
    m = re.match(r"^BM_([A-Za-z0-9]+)_(.+)$", name)
    if m:
        tasks.setdefault(m.group(2), {})[m.group(1)] = row
printed = False
for task, libs in tasks.items():
    if "Orthoset" not in libs or len(libs) < 2:
        continue
    if not printed:
        print("\nratios of median CPU time, peer / Orthoset (> 1: Orthoset is faster)")
        printed = True
    base = libs["Orthoset"][2]
    for lib, row in libs.items():
        if lib != "Orthoset":
            print(f"  {task:40} {lib:10} {row[2] / base:8.1f}x")
PY
echo "benchmark output: $out"
exit $status
