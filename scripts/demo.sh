#!/usr/bin/env bash
# The main job on the built-in demo case. Usage: scripts/demo.sh ORTHOSET_BINARY OUTPUT_DIR
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
"$bin" --version
echo "demo: outputs in $out"

# Pictures (orthoset render, docs/rendering.md): every mesh of the demo outputs, with its Teeth3DS label
# file when one lies beside it (NAME.ply + NAME.json). Keep this step after the steps that write meshes.
for mesh in "$out"/*.ply; do
  [ -e "$mesh" ] || continue
  base=${mesh%.ply}
  labels=()
  if [ -f "$base.json" ]; then labels=(--labels "$base.json"); fi
  "$bin" render "$mesh" "${labels[@]}" --outline --view occlusal -o "$base-occlusal.png"
  "$bin" render "$mesh" "${labels[@]}" --outline --view frontal -o "$base-frontal.png"
  "$bin" render "$mesh" "${labels[@]}" --scalar curvature --view occlusal -o "$base-curvature.png"
done
