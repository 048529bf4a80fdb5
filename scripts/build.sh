#!/usr/bin/env bash
# Configures (once) and builds Release into build/. Incremental on later runs.
# Extra arguments go to `cmake --build` (e.g. --target bathyslam).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
EXTRA=()
[ "${CI:-}" = "true" ] && EXTRA+=(-DBATHYSLAM_WERROR=ON)
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "${EXTRA[@]}"
fi
cmake --build "$BUILD_DIR" -j "${JOBS:-$(nproc)}" "$@"
