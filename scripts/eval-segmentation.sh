#!/usr/bin/env bash
# Segments every labelled scan of the shared corpus in automatic and in seeded mode and scores both with
# `orthoset eval-seg` and with the reference shared/tools/segmetrics.py (their summaries must agree).
#   scripts/eval-segmentation.sh [ORTHOSET_BINARY] [OUT_DIR] [SCANS_DIR]
# Writes OUT_DIR/{automatic,seeded}/<ID>.json (predictions), OUT_DIR/{automatic,seeded}.txt (per-scan lines
# and the summary), OUT_DIR/{automatic,seeded}.json (every number) and OUT_DIR/worst-automatic.txt.
# Nothing derived from the corpus belongs in the repository: OUT_DIR defaults to build/eval-segmentation.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/build/release/src/cli/orthoset}"
out="${2:-$here/build/eval-segmentation}"
scans="${3:-$here/../shared/data/scans}"
ref="$(dirname "$scans")/../tools/segmetrics.py"
[ -f "$ref" ] || ref="$here/../shared/tools/segmetrics.py"
[ -d "$scans" ] || { echo "no corpus at $scans" >&2; exit 2; }
mkdir -p "$out/automatic" "$out/seeded"
n=0
start=$(date +%s)
for gt in "$scans"/*.json; do
  id="$(basename "$gt" .json)"
  [ -f "$scans/$id.ply" ] || continue
  "$bin" segment "$scans/$id.ply" --labels "$out/automatic/$id.json" > /dev/null
  "$bin" segment "$scans/$id.ply" --seeds-from-labels "$gt" --labels "$out/seeded/$id.json" > /dev/null
  n=$((n + 1))
  printf '\r%d scans segmented' "$n" >&2
done
echo >&2
echo "segmented $n scans twice in $(( $(date +%s) - start )) s" >&2
status=0
for mode in automatic seeded; do
  "$bin" eval-seg --dir "$out/$mode" --gt "$scans" --json "$out/$mode.json" > "$out/$mode.txt"
  ours="$(tail -1 "$out/$mode.txt")"
  if command -v python3 > /dev/null && [ -f "$ref" ]; then
    theirs="$(python3 "$ref" "$scans" "$out/$mode" --quiet | tail -1)"
    if [ "$ours" == "$theirs" ]; then echo "$mode: orthoset eval-seg == segmetrics.py"; else
      echo "$mode: MISMATCH"; echo "  orthoset:     $ours"; echo "  segmetrics.py: $theirs"; status=1; fi
  fi
  echo "$mode: $ours"
done
# The ten worst scans of the automatic mode by tooth_iou_all (the IoU over every GT tooth, 0 when missed).
grep -v '^n_scans' "$out/automatic.txt" | grep -v '^no prediction' |
  sed -E 's/^([^ ]+) .*tooth_iou_all=([0-9.]+).*$/\2 \1/' | sort -n | head -10 > "$out/worst-automatic.txt"
echo "worst ten (automatic, tooth_iou_all): $(tr '\n' ' ' < "$out/worst-automatic.txt")"
# Pictures of the worst ten (automatic labels beside the ground truth), when the renderer is built.
if "$bin" render --help > /dev/null 2>&1; then
  mkdir -p "$out/worst"
  while read -r _ id; do
    "$bin" render "$scans/$id.ply" --labels "$out/automatic/$id.json" --outline --view occlusal \
      -o "$out/worst/$id-automatic.png" > /dev/null 2>&1 || true
    "$bin" render "$scans/$id.ply" --labels "$scans/$id.json" --outline --view occlusal \
      -o "$out/worst/$id-truth.png" > /dev/null 2>&1 || true
  done < "$out/worst-automatic.txt"
  echo "pictures of the worst ten: $out/worst/"
fi
exit $status
