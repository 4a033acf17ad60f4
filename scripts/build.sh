#!/usr/bin/env bash
# Installs what is missing and builds conetrace (Release) into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
echo "build: configuring build/release" >&2
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
