#!/usr/bin/env bash
# Installs what is missing, builds, and renders the default scene (three spheres under a sphere light).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
mkdir -p out
start=$(date +%s%N)
./build/release/conetrace render scenes/three-spheres.json -o out/three-spheres.png "$@"
ms=$((($(date +%s%N) - start) / 1000000))
printf 'image: %s/out/three-spheres.png (%d.%03d s wall clock, including start-up)\n' "$PWD" $((ms / 1000)) $((ms % 1000))
