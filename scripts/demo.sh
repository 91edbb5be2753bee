#!/usr/bin/env bash
# The main job on the built-in demo case. Usage: scripts/demo.sh ORTHOSET_BINARY OUTPUT_DIR
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
"$bin" --version
echo "demo: outputs in $out"

# Demo case (orthoset synth, docs/synth.md): a synthetic upper and lower arch in occlusion with exact
# ground truth (Teeth3DS labels beside each mesh, tooth poses in demo.poses.json); mild crowding.
"$bin" synth --jaw both --seed 1 --crowding 2 --vertices 100000 -o "$out/demo.ply"
echo "demo: synthetic arches $out/demo-upper.ply, $out/demo-lower.ply (labels .json, poses demo.poses.json)"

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

# Both arches of the demo case in one picture (in occlusion), when the renderer is built.
if "$bin" render --help >/dev/null 2>&1; then
  "$bin" render "$out/demo-upper.ply" "$out/demo-lower.ply" --view frontal -o "$out/demo-bite-frontal.png"
  "$bin" render "$out/demo-upper.ply" "$out/demo-lower.ply" --view right -o "$out/demo-bite-right.png"
  echo "demo: pictures in $out/*.png"
fi
