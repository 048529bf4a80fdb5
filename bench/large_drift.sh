#!/usr/bin/env bash
# Issue 5 acceptance: large drift (tens of metres, beyond ICP's basin) on both scenes.
# For each scene: the default-drift survey with the default preset (the reference), and
# the large-drift survey with the default preset (coarse alignment off), with the
# large-drift preset (coarse alignment and widened candidates on), and with that preset
# but coarse alignment off (the widened candidates alone).
# Usage: bench/large_drift.sh [small|full]   (BIN, BENCH_DIR, DRIFT_POCKMARKS, DRIFT_PIPELINE
# override; a DRIFT_* may list several factors). Writes $BENCH_DIR/large_drift_table.md and prints it.
set -euo pipefail
cd "$(dirname "$0")/.."
SCALE=${1:-small}
BIN=${BIN:-build/bin/bathyslam}
WORK=${BENCH_DIR:-bench/out}/large-drift-$SCALE
DRIFT_POCKMARKS=${DRIFT_POCKMARKS:-"2 3"}
DRIFT_PIPELINE=${DRIFT_PIPELINE:-6}
mkdir -p "$WORK"
TABLE="$WORK/large_drift_table.md"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
echo "Machine: $(nproc) cores; $(date -u +%F); scale $SCALE, seed 1" > "$TABLE"
echo >> "$TABLE"
echo "| scene | drift factor (max DR error) | config | pairs accepted | submap ATE DR [m] | submap ATE optimised [m] | nav ATE optimised [m] | consistency [m] (truth) | wall [s] |" >> "$TABLE"
echo "|---|---|---|---|---|---|---|---|---|" >> "$TABLE"
for scene in pockmarks pipeline; do
  drift_var=DRIFT_${scene^^}
  for drift in 1 ${!drift_var}; do  # a list: several large drifts
    survey="$WORK/$scene-d$drift"
    if [ ! -f "$survey/sim.yaml" ]; then
      "$BIN" simulate --scene "$scene" --scale "$SCALE" --seed 1 --drift "$drift" --out "$survey" > "$survey.sim.log"
    fi
    maxdrift=$(grep -o 'max DR drift [0-9.]*' "$survey.sim.log" | awk '{print $4}')
    runs=("default:configs/$scene.yaml:")
    [ "$drift" != 1 ] && runs+=("large-drift, coarse off:configs/$scene-large-drift.yaml:coarse.method=none"
                                "large-drift (coarse auto):configs/$scene-large-drift.yaml:")
    for r in "${runs[@]}"; do
      IFS=: read -r name cfg set <<< "$r"
      out="$WORK/$scene-d$drift-$(echo "$name" | tr -cd 'a-z0-9')"
      args=(run --survey "$survey" --config "$cfg" --out "$out")
      [ -n "$set" ] && args+=(--set "$set")
      start=$(date +%s.%N)
      "$BIN" "${args[@]}" > "$out.log" 2>&1
      wall=$(python3 -c "import time; print('%.1f' % (time.time() - $start))")
      M="$out/metrics.json"
      echo "| $scene | $drift ($(printf %.1f "$maxdrift") m) | $name | $(json "$M" "'%d / %d' % (d['pairs_accepted'], d['pairs'])") | $(json "$M" "'%.3f' % d['maps']['dead_reckoning']['submap_ate_rms']") | $(json "$M" "'%.3f' % d['maps']['optimized']['submap_ate_rms']") | $(json "$M" "'%.3f' % d['maps']['optimized']['nav_ate_rms']") | $(json "$M" "'%.4f (%.4f)' % (d['maps']['optimized']['consistency_rms'], d['maps']['ground_truth']['consistency_rms'])") | $wall |" >> "$TABLE"
    done
  done
done
cat "$TABLE"
