#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD_DIR for SECONDS each, on a copy of its seed corpus
# (fuzz/corpus/<reader>/; the mesh fuzzer gets the stl, ply and obj corpora), so the repository
# is never written to. Fails (exit 1) on any finding: crash, sanitizer report, leak, timeout,
# uncaught exception or an allocation over the limit. Findings are kept under $ORTHOSET_FUZZ_OUT
# (default: a temporary folder, printed at the end).
# Usage: scripts/run-fuzzers.sh BUILD_DIR SECONDS
set -euo pipefail
build_dir=${1:?usage: run-fuzzers.sh BUILD_DIR SECONDS}
seconds=${2:?usage: run-fuzzers.sh BUILD_DIR SECONDS}
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${ORTHOSET_FUZZ_OUT:-$(mktemp -d "${TMPDIR:-/tmp}/orthoset-fuzz.XXXXXX")}
mkdir -p "$out"

shopt -s nullglob
fuzzers=("$build_dir"/*_fuzz)
if [ ${#fuzzers[@]} -eq 0 ]; then
  echo "run-fuzzers.sh: no *_fuzz programs in $build_dir (build the 'fuzz' preset first)" >&2
  exit 1
fi

failed=()
for bin in "${fuzzers[@]}"; do
  [ -x "$bin" ] || continue
  name=$(basename "$bin" _fuzz)
  corpus="$out/$name/corpus"
  artifacts="$out/$name/findings"
  mkdir -p "$corpus" "$artifacts"
  case "$name" in
    mesh) seeds=(stl ply obj) ;;
    *) seeds=("$name") ;;
  esac
  for s in "${seeds[@]}"; do
    if [ -d "$repo/fuzz/corpus/$s" ]; then cp "$repo/fuzz/corpus/$s"/* "$corpus"/ 2>/dev/null || true; fi
  done
  log="$out/$name/fuzz.log"
  echo "== $name: ${seconds}s, $(ls "$corpus" | wc -l) seeds"
  set +e
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1)
  if [ $rc -ne 0 ]; then
    echo "   FINDING (exit $rc): see $log and $artifacts"
    grep -E 'ERROR|SUMMARY|==[0-9]+==|terminate called|what\(\)' "$log" | head -5 | sed 's/^/   /'
    failed+=("$name")
  else
    echo "   ok: ${execs:-?} runs, ${cov:-cov: ?}, corpus grew to $(ls "$corpus" | wc -l) inputs"
  fi
done

echo "fuzz output: $out"
if [ ${#failed[@]} -ne 0 ]; then
  echo "run-fuzzers.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
