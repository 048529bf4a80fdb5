#!/usr/bin/env bash
# Issue 18: time and peak memory of `bathyslam run` against survey size. Per size, a long
# pockmarks survey (full-scale sonar: 256 beams at 2.5 Hz, 1.5 m/s) is simulated straight
# to pings.bin (`simulate --lines N --line-length L --format bin`, streamed), then run with
# the derived settings under /usr/bin/time -v. Prints (and writes) a table: soundings,
# wall time, peak RSS, bytes per sounding, nav ATE (DR -> optimised), and the log-log slope
# of wall time and of peak RSS between consecutive sizes and from the first to the last.
# Not in ctest (minutes to hours). State the machine load with the numbers: the load
# average before and after each run is in the table.
# Usage: bench/scale.sh [SIZE ...]   SIZE: 1e6 | 1e7 | 3e7 | 1e8 (default "1e6 1e7")
#   BIN (default build/bin/bathyslam), BENCH_DIR (default bench/out), SEED (default 1),
#   KEEP=1 keeps the simulated surveys and run outputs.
# Writes $BENCH_DIR/scale/scale_table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/bathyslam}
WORK=${BENCH_DIR:-bench/out}/scale
SEED=${SEED:-1}
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(1e6 1e7)
mkdir -p "$WORK"
TABLE="$WORK/scale_table.md"

# Lines and line length per size: about 427 soundings per metre of line, blocks of 8 lines
# 45 m apart with cross lines every 480 m (sim/simulator.hpp).
pattern() {
  case $1 in
    1e6) echo "4 560" ;;
    1e7) echo "16 1400" ;;
    3e7) echo "32 2000" ;;
    1e8) echo "48 4800" ;;
    *) echo "bench/scale.sh: unknown size $1 (1e6, 1e7, 3e7 or 1e8)" >&2; exit 2 ;;
  esac
}

rows=()
for size in "${SIZES[@]}"; do
  read -r lines length <<< "$(pattern "$size")"
  survey="$WORK/survey-$size"
  out="$WORK/run-$size"
  rm -rf "$survey" "$out"
  "$BIN" simulate --scene pockmarks --scale full --seed "$SEED" --lines "$lines" \
    --line-length "$length" --format bin --out "$survey" > "$WORK/sim-$size.log"
  load0=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -v "$BIN" run --survey "$survey" --out "$out" --quiet > "$WORK/run-$size.log" \
    2> "$WORK/time-$size.log"
  load1=$(cut -d' ' -f1 /proc/loadavg)
  soundings=$(grep -o '[0-9]* soundings' "$WORK/sim-$size.log" | head -1 | awk '{print $1}')
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0;
    for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$WORK/time-$size.log")
  rss_kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$WORK/time-$size.log")
  cpu=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$WORK/time-$size.log")
  ate=$(awk -F'|' '/^\| dead reckoning/ && dr == "" {dr = $5} /^\| optimized/ && op == "" {op = $5}
    END {gsub(/ /, "", dr); gsub(/ /, "", op); print dr " -> " op}' "$WORK/run-$size.log")
  pairs=$(grep -o '[0-9]* submaps, [0-9]* overlapping pairs, [0-9]* registrations accepted' \
    "$WORK/run-$size.log")
  rows+=("$size $soundings $wall $rss_kb $load0 $load1 $cpu|$ate|$pairs|$lines x $length m")
  echo "scale: $size: $soundings soundings, $wall s, $rss_kb kB peak, ATE $ate, $pairs" >&2
  [ "${KEEP:-0}" = 1 ] || rm -rf "$survey" "$out"
done

{
  echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo)," \
    "shared with other sessions (load average before/after each run in the table); $(date -u +%F);" \
    "bathyslam $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
  echo
  echo "| target | lines x length | soundings | submaps, pairs | wall [s] | CPU [s] | peak RSS [MB] | bytes / sounding | nav ATE DR -> optimised [m] | load before / after |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for r in "${rows[@]}"; do
    IFS='|' read -r nums ate pairs pat <<< "$r"
    read -r size soundings wall rss load0 load1 cpu <<< "$nums"
    awk -v size="$size" -v pat="$pat" -v n="$soundings" -v wall="$wall" -v rss="$rss" -v cpu="$cpu" \
      -v ate="$ate" -v l0="$load0" -v l1="$load1" \
      -v pairs="$(echo "$pairs" | sed 's/ overlapping pairs, / pairs, /; s/ registrations accepted/ accepted/')" \
      'BEGIN {printf "| %s | %s | %d | %s | %.0f | %.0f | %.0f | %.0f | %s | %s / %s |\n", size, pat, n,
        pairs, wall, cpu, rss / 1024, rss * 1024 / n, ate, l0, l1}'
  done
  echo
  # Log-log slopes: d log(wall) / d log(soundings), and the same for peak RSS.
  printf '%s\n' "${rows[@]}" | awk -F'|' '{split($1, v, " "); n++; s[n] = v[2]; w[n] = v[3]; m[n] = v[4]; c[n] = v[7]}
    function slope(a, b, x) { return log(x[b] / x[a]) / log(s[b] / s[a]) }
    function line(a, b) {
      printf "log-log slope %s -> %s soundings: wall %.2f, CPU %.2f, peak RSS %.2f\n", s[a], s[b],
        slope(a, b, w), slope(a, b, c), slope(a, b, m)
    }
    END {
      for (i = 2; i <= n; i++) line(i - 1, i);
      if (n > 2) line(1, n);
    }'
} > "$TABLE"
cat "$TABLE"
