#!/usr/bin/env bash
# Installs missing packages, checks the formatting, builds, runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh --tests --cluster  # --cluster: the `cluster` ctest cases (Slurm, GNU parallel)
scripts/format.sh --check  # unformatted code fails the build (.clang-format)
scripts/build.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
