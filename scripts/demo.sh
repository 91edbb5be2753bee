#!/usr/bin/env bash
# The main job on the built-in demo case. Usage: scripts/demo.sh ORTHOSET_BINARY OUTPUT_DIR
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
"$bin" --version

# --- Foundation: inspect, clean up and measure a scan (info, convert, repair, curvature) ---
# A damaged arch-like surface shows the clean-up tools: half a tube bent into a horseshoe (the gum) with
# 14 bumps along its crest (the crowns), open at the bottom like an intra-oral scan, with a small hole
# and a crumb of debris for repair.
arch="$out/demo-arch.obj"
awk 'BEGIN {
  pi = 3.141592653589793; np = 420; nt = 48; R = 25; r = 6;
  for (i = 0; i <= np; i++) {
    phi = pi * i / np;                       # horseshoe: half a ring
    for (j = 0; j <= nt; j++) {
      th = pi * j / nt;                      # upper half of the tube
      tooth = 0.5 + 0.5 * cos(28 * phi);     # 14 crowns along the arch
      bump = 3.0 * tooth ^ 4 * sin(th) ^ 6;  # crowns rise from the crest, grooves between them
      rr = r + bump;
      x = (R + rr * cos(th)) * cos(phi); y = (R + rr * cos(th)) * sin(phi); z = rr * sin(th);
      printf "v %.5f %.5f %.5f\n", x, y, z;
    }
  }
  for (i = 0; i < np; i++) for (j = 0; j < nt; j++) {
    if (i == 200 && j == 20) continue;       # a small hole
    a = i * (nt + 1) + j + 1; b = a + nt + 1;
    printf "f %d %d %d\nf %d %d %d\n", a, b, b + 1, a, b + 1, a + 1;
  }
  n = (np + 1) * (nt + 1);                   # debris: a 0.5 mm tetrahedron floating beside the arch
  printf "v 0 -10 0\nv 0.5 -10 0\nv 0 -9.5 0\nv 0 -10 0.5\n";
  printf "f %d %d %d\nf %d %d %d\nf %d %d %d\nf %d %d %d\n", n+1, n+3, n+2, n+1, n+2, n+4, n+1, n+4, n+3, n+2, n+3, n+4;
}' > "$arch"
echo "== orthoset info (generated arch)"
"$bin" info "$arch"
echo "== orthoset convert to STL (corners unshared) and repair (weld, debris, holes)"
"$bin" convert "$arch" "$out/demo-arch.stl"
"$bin" repair "$out/demo-arch.stl" "$out/demo-arch-repaired.ply" --min-faces 50 --fill-holes 5
echo "== orthoset curvature (k_min: grooves blue, crowns red)"
"$bin" curvature "$out/demo-arch-repaired.ply" "$out/demo-arch-curvature.ply" --radius 1.0
outputs=("$out/demo-arch.obj" "$out/demo-arch-repaired.ply" "$out/demo-arch-curvature.ply")

# A real labelled scan when the developers' shared data is next to the repository.
here=$(cd "$(dirname "$0")/.." && pwd)
scan="$here/../shared/data/scans/t3ds-013H18FF-upper"
if [[ -f "$scan.ply" && -f "$scan.json" ]]; then
  echo "== orthoset info + curvature on a real scan (shared data)"
  "$bin" info "$scan.ply" --labels "$scan.json"
  "$bin" curvature "$scan.ply" "$out/scan-curvature.ply" --radius 1.0
  outputs+=("$out/scan-curvature.ply")
fi
echo "demo: curvature and repair outputs:"
printf '  %s\n' "${outputs[@]}"


# Demo case (orthoset synth, docs/synth.md): a synthetic upper and lower arch in occlusion with exact
# ground truth (Teeth3DS labels beside each mesh, tooth poses in demo.poses.json); mild crowding.
"$bin" synth --jaw both --seed 1 --crowding 2 --vertices 100000 -o "$out/demo.ply"
echo "demo: synthetic arches $out/demo-upper.ply, $out/demo-lower.ply (labels .json, poses demo.poses.json)"

# Crown segmentation (docs/segmentation.md): both demo arches segmented automatically into one case
# folder (docs/cases.md), scored against the synthetic ground truth, and pictured with their labels.
case="$out/demo-case"
rm -rf "$case"
for jaw in upper lower; do
  "$bin" segment "$out/demo-$jaw.ply" --jaw "$jaw" -o "$case" --labels "$out/demo-$jaw-segmented.json"
  "$bin" eval-seg "$out/demo-$jaw-segmented.json" "$out/demo-$jaw.json" --no-mesh | tail -1
  if "$bin" render --help >/dev/null 2>&1; then
    "$bin" render "$out/demo-$jaw.ply" --labels "$out/demo-$jaw-segmented.json" --outline --view occlusal \
      -o "$out/demo-$jaw-segmented-occlusal.png"
  fi
done
echo "demo: case $case (both arches segmented), pictures demo-*-segmented-occlusal.png"

# Collision detection (docs/collision.md): every tooth pair of the case, the upper central incisors
# moved 1.5 mm towards each other (+x is the patient's right in the --jaw both frame, docs/synth.md);
# the first contact per pair.
cat > "$out/demo-crowding-poses.json" <<'POSES'
{"teeth": {"11": {"translation": [-1.5, 0, 0]}, "21": {"translation": [1.5, 0, 0]}}}
POSES
echo "== orthoset collide (the demo case, 11 and 21 moved towards each other)"
"$bin" collide "$case" --poses scan --to "$out/demo-crowding-poses.json" | tail -4

# --- Gum deformation and the stage model (docs/gum.md) ---
# A synthetic open upper arch with ground-truth labels; the central incisor 11 moved 1 mm labially
# (+y, the arch frame's anterior) and tipped 5 degrees; the gum follows and the result gets a 16 mm base.
echo "== orthoset deform (synthetic arch, incisor 11 moved, gum deformed, flat base)"
"$bin" synth --jaw upper --seed 3 --open --vertices 30000 -o "$out/deform-before.ply"
cat > "$out/deform-poses.json" <<'POSES'
{"teeth": {"11": {"translation": [0, 1.0, 0], "axis": [1, 0, 0], "angle_deg": 5}}}
POSES
"$bin" deform "$out/deform-before.ply" --labels "$out/deform-before.json" --poses "$out/deform-poses.json" \
  --base 16 -o "$out/deform-after.ply" || echo "demo: deform reported a failed check (exit $?)"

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

echo "demo: done; every output (meshes, labels, segmentations, pictures) is in $out"
