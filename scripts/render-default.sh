#!/usr/bin/env bash
# Installs what is missing, builds, and renders the default scene (three spheres under a sphere light), and the
# paper's soft-shadowed bunny beside it. Extra arguments go to both renders (e.g. --threads 1).
set -euo pipefail
cd "$(dirname "$0")/.."
# The build shows one line per step ([12/80] Building ...) so a first build of several minutes does not look hung.
echo "render-default: installing what is missing and building (the first build takes minutes)" >&2
bash scripts/build.sh
mkdir -p out
for scene in three-spheres bunny; do
  start=$(date +%s%N)
  ./build/release/conetrace render "scenes/$scene.json" -o "out/$scene.png" "$@"
  ms=$((($(date +%s%N) - start) / 1000000))
  printf 'image: %s/out/%s.png (%d.%03d s wall clock, including start-up)\n' "$PWD" "$scene" $((ms / 1000)) $((ms % 1000))
done
