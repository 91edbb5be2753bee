#!/usr/bin/env bash
# Installs the Debian packages Orthoset needs that are missing; idempotent (apt-get only what is missing).
# Usage: scripts/install-deps.sh [core|bench]   core: build, demo and tests; bench: also the peer libraries.
# Works as root or through sudo. Nothing is downloaded but Debian packages.
set -euo pipefail
set_name=${1:-core}

core=(
  build-essential cmake ninja-build ccache pkg-config git python3
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev    # CGAL and OpenVDB headers need Boost
  libtbb-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libopenvdb-dev libfcl-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libegl-dev libegl1-mesa-dev libgl-dev libpng-dev   # headless rendering
  libegl-mesa0 libgl1-mesa-dri                                      # EGL surfaceless + llvmpipe (not pulled with --no-install-recommends)
  clang-14 libclang-rt-14-dev clang-format                          # fuzzers and format check
  xvfb xauth imagemagick
)
bench=(libassimp-dev libopen3d-dev)

case "$set_name" in
  core) wanted=("${core[@]}") ;;
  bench) wanted=("${core[@]}" "${bench[@]}") ;;
  *) echo "install-deps.sh: unknown set '$set_name' (use core or bench)" >&2; exit 2 ;;
esac

missing=()
for pkg in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps.sh: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  sudo_cmd=()
elif command -v sudo >/dev/null 2>&1; then
  sudo_cmd=(sudo)
else
  echo "install-deps.sh: missing packages (${missing[*]}) and neither root nor sudo available" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
if ! "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"; then
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
