#!/usr/bin/env bash
# The main job on the built-in demo case. Usage: scripts/demo.sh ORTHOSET_BINARY OUTPUT_DIR
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
"$bin" --version
echo "demo: outputs in $out"
