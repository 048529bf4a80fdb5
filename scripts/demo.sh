#!/usr/bin/env bash
# Quick start: installs missing packages, builds Release into build/, simulates a
# pockmarks survey, runs the whole pipeline on it, prints the before/after table and
# writes the QC report (out/demo/result/report.html). Builds only the program, not the
# tests and benchmarks (scripts/test.sh builds those).
# Idempotent: a second run reuses the build and the simulated survey.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/build.sh --target bathyslam
OUT=${DEMO_DIR:-out/demo}
SCALE=${DEMO_SCALE:-full}
BIN=build/bin/bathyslam
if [ ! -f "$OUT/survey/sim.yaml" ] || ! grep -q "scale: $SCALE" "$OUT/survey/sim.yaml"; then
  "$BIN" simulate --scene pockmarks --scale "$SCALE" --seed 1 --out "$OUT/survey"
fi
"$BIN" run --survey "$OUT/survey" --config configs/pockmarks.yaml --out "$OUT/result" --quiet
echo
echo "survey:  $OUT/survey   (nav.csv = dead reckoning, nav_truth.csv = truth)"
echo "results: $OUT/result   (map.ply, dem.tif, nav_corrected.csv, metrics.json, ...)"
echo "report:  $OUT/result/report.html   (open it in a web browser, e.g. xdg-open or file://$(pwd)/$OUT/result/report.html)"
