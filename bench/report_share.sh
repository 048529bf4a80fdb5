#!/usr/bin/env bash
# Report generation's share of the full pockmarks run (issue 17: at most 10 %).
# Simulates `--scene pockmarks --scale full --seed 1` once, runs it with
# configs/pockmarks.yaml REPEAT times (default 3) and splits each run's wall time into the
# QC report (its extra files + report.html, as timed by the run) and the rest; then
# times `bathyslam report --run` (the report drawn again from the files alone).
# Usage: bench/report_share.sh   (env REPEAT, BENCH_DIR). Writes bench/out/report_share.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh >/dev/null
scripts/build.sh --target bathyslam >/dev/null
BIN=build/bin/bathyslam
WORK=${BENCH_DIR:-bench/out}
REPEAT=${REPEAT:-3}
survey="$WORK/pockmarks-full"
mkdir -p "$WORK"
[ -f "$survey/sim.yaml" ] || "$BIN" simulate --scene pockmarks --scale full --seed 1 --out "$survey" >/dev/null
now() { date +%s.%N; }
TABLE="$WORK/report_share.md"
{
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
  echo
  echo "| run | wall time of \`bathyslam run\` [s] | of which QC report [s] | share | \`bathyslam report --run\` [s] | report.html [KiB] |"
  echo "|---|---|---|---|---|---|"
} > "$TABLE"
for i in $(seq "$REPEAT"); do
  out="$WORK/report-share-run"
  t0=$(now)
  "$BIN" run --survey "$survey" --config configs/pockmarks.yaml --out "$out" --quiet > "$WORK/report-share.txt" 2>&1
  t1=$(now)
  report=$(sed -n 's/^QC report: .* drawn in \([0-9.e+-]*\) s.*/\1/p' "$WORK/report-share.txt")
  [ -n "$report" ] || { cat "$WORK/report-share.txt"; echo "report_share.sh: no report time in the run's output"; exit 1; }
  t2=$(now)
  "$BIN" report --run "$out" > /dev/null
  t3=$(now)
  kib=$(( $(stat -c %s "$out/report.html") / 1024 ))
  awk -v i="$i" -v t0="$t0" -v t1="$t1" -v r="$report" -v t2="$t2" -v t3="$t3" -v k="$kib" 'BEGIN {
    w = t1 - t0; printf "| %d | %.2f | %.2f | %.1f %% | %.2f | %d |\n", i, w, r, 100 * r / w, t3 - t2, k }' >> "$TABLE"
done
cat "$TABLE"
