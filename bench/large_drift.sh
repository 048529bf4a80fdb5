#!/usr/bin/env bash
# Issue 5 acceptance: large drift (tens of metres, beyond ICP's basin) on both scenes.
# Per scene and seed: the default-drift survey with the default preset (the reference),
# and each large-drift survey with the default preset (no coarse alignment: the failure),
# with the large-drift preset, and with that preset less its coarse alignment or less its
# pose vote (what each part contributes). The submap ATE is also given as a multiple of
# the reference's (the target: within 2x).
# Large-drift surveys (bathyslam simulate): "bias:F" multiplies the systematic heading
# errors (compass bias, deviation) by F; "drift:F" multiplies every DR error by F.
# Usage: bench/large_drift.sh [small|full]
#   BIN, BENCH_DIR, SEEDS (default "1"), DRIFT_POCKMARKS (default "bias:4 bias:8 drift:2"),
#   DRIFT_PIPELINE (default "bias:4 bias:8 drift:6") override.
# Writes $BENCH_DIR/large-drift-SCALE/large_drift_table.md and prints it.
set -euo pipefail
cd "$(dirname "$0")/.."
SCALE=${1:-small}
BIN=${BIN:-build/bin/bathyslam}
WORK=${BENCH_DIR:-bench/out}/large-drift-$SCALE
SEEDS=${SEEDS:-1}
DRIFT_POCKMARKS=${DRIFT_POCKMARKS:-"bias:4 bias:8 drift:2"}
DRIFT_PIPELINE=${DRIFT_PIPELINE:-"bias:4 bias:8 drift:6"}
mkdir -p "$WORK"
TABLE="$WORK/large_drift_table.md"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
echo "Machine: $(nproc) cores; $(date -u +%F); scale $SCALE" > "$TABLE"
echo >> "$TABLE"
echo "| seed | scene | survey (max DR error) | config | pairs accepted | submap ATE DR [m] | submap ATE optimised [m] | × reference | nav ATE optimised [m] | consistency [m] (truth) | wall [s] |" >> "$TABLE"
echo "|---|---|---|---|---|---|---|---|---|---|---|" >> "$TABLE"
for seed in $SEEDS; do
  for scene in pockmarks pipeline; do
    drift_var=DRIFT_${scene^^}
    ref=""
    for spec in default:1 ${!drift_var}; do
      IFS=: read -r kind factor <<< "$spec"
      survey="$WORK/$scene-s$seed-$kind$factor"
      if [ ! -f "$survey/sim.yaml" ]; then
        flag=(); [ "$kind" = bias ] && flag=(--bias "$factor"); [ "$kind" = drift ] && flag=(--drift "$factor")
        "$BIN" simulate --scene "$scene" --scale "$SCALE" --seed "$seed" "${flag[@]}" --out "$survey" > "$survey.sim.log"
      fi
      maxdrift=$(grep -o 'max DR drift [0-9.]*' "$survey.sim.log" | awk '{print $4}')
      runs=("default:configs/$scene.yaml:")
      [ "$kind" != default ] && runs+=("large-drift, coarse off:configs/$scene-large-drift.yaml:coarse.method=none"
                                       "large-drift, vote off:configs/$scene-large-drift.yaml:validation.pose_vote=false"
                                       "large-drift:configs/$scene-large-drift.yaml:")
      for r in "${runs[@]}"; do
        IFS=: read -r name cfg set <<< "$r"
        out="$survey-$(echo "$name" | tr -cd 'a-z0-9')"
        args=(run --survey "$survey" --config "$cfg" --out "$out")
        [ -n "$set" ] && args+=(--set "$set")
        start=$(date +%s.%N)
        "$BIN" "${args[@]}" > "$out.log" 2>&1
        wall=$(python3 -c "import time; print('%.1f' % (time.time() - $start))")
        M="$out/metrics.json"
        ate=$(json "$M" "'%.3f' % d['maps']['optimized']['submap_ate_rms']")
        [ -z "$ref" ] && ref=$ate
        echo "| $seed | $scene | $kind ×$factor ($(printf %.1f "$maxdrift") m) | $name | $(json "$M" "'%d / %d' % (d['pairs_accepted'], d['pairs'])") | $(json "$M" "'%.3f' % d['maps']['dead_reckoning']['submap_ate_rms']") | $ate | $(python3 -c "print('%.2f' % ($ate / $ref))") | $(json "$M" "'%.3f' % d['maps']['optimized']['nav_ate_rms']") | $(json "$M" "'%.4f (%.4f)' % (d['maps']['optimized']['consistency_rms'], d['maps']['ground_truth']['consistency_rms'])") | $wall |" >> "$TABLE"
      done
    done
  done
done
cat "$TABLE"
