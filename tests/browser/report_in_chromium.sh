#!/usr/bin/env bash
# ctest report_in_chromium: simulate a small pockmarks survey, run it, draw the report
# again with `bathyslam report` (must be byte-identical), check the progress lines of a
# non-terminal stderr, then open report.html in headless Chromium.
# usage: report_in_chromium.sh BATHYSLAM PYTHON3 SOURCE_DIR WORK_DIR   (env SCALE: small|full)
set -euo pipefail
BIN=$1 PY=$2 SRC=$3 OUT=$4
SCALE=${SCALE:-small}
rm -rf "$OUT/result" "$OUT/screenshots"
mkdir -p "$OUT"
if [ ! -f "$OUT/survey/sim.yaml" ] || ! grep -q "scale: $SCALE" "$OUT/survey/sim.yaml"; then
  rm -rf "$OUT/survey"
  "$BIN" simulate --scene pockmarks --scale "$SCALE" --seed 1 --out "$OUT/survey"
fi
"$BIN" run --survey "$OUT/survey" --config "$SRC/configs/pockmarks.yaml" --out "$OUT/result" \
  > "$OUT/run.out" 2> "$OUT/run.err"
cat "$OUT/run.out"
for stage in "reading pings.csv" "submaps and filters" "pair registration" "optimisation" "evaluation"; do
  grep -q "^$stage: .*(done)$" "$OUT/run.err" || { echo "FAIL: no progress line for '$stage' in $OUT/run.err"; exit 1; }
done
if grep -q $'\r' "$OUT/run.err"; then echo "FAIL: terminal redraws in a non-terminal stderr"; exit 1; fi
for f in report.html consistency.tif consistency_dr.tif dem_dr.tif tracks.csv run.json; do
  [ -s "$OUT/result/$f" ] || { echo "FAIL: run left no $f"; exit 1; }
done
cp "$OUT/result/report.html" "$OUT/report_of_run.html"
"$BIN" report --run "$OUT/result"
cmp "$OUT/report_of_run.html" "$OUT/result/report.html" || { echo "FAIL: bathyslam report drew a different report"; exit 1; }
exec "$PY" "$SRC/tests/browser/check_report.py" "$OUT/result/report.html" "$OUT/screenshots"
