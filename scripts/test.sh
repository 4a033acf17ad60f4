#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite; then the same suite under ASan+UBSan and the
# fuzz targets for a bounded time (scripts/test-sanitize.sh). CONETRACE_SKIP_SANITIZE=1 skips the second part.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -j "$(nproc)"
if [[ ${CONETRACE_SKIP_SANITIZE:-0} != 1 ]]; then
  bash scripts/test-sanitize.sh
fi
