#!/usr/bin/env bash
# Calibration of the stated uncertainty (docs/uncertainty.md) on simulated surveys with
# known truth: per survey, the share of soundings whose true horizontal / vertical error
# lies inside their THU / TVU (95 %), and of grid cells inside their uncertainty, for the
# optimised map and for dead reckoning. pockmarks and pipeline run with their configs,
# random scenes with the derived settings; every run is told the simulated sonar's noise
# (what a vessel file states: range, beam angle, pressure depth — random scenes draw them)
# and that the simulator has no sound-speed error; nothing else.
#
# Usage: bench/uncertainty_calibration.sh
# Environment:
#   SCENES  (default "pockmarks pipeline random")   SEEDS (default "1 2 3 4 5")
#   SCALE   (default small)                          BENCH_DIR (default bench/out/uncertainty)
#   SET     extra key=value settings for every run, space-separated
# Develop on other seeds (e.g. SEEDS="101 102 103"), report on the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/bin/bathyslam
WORK=${BENCH_DIR:-bench/out/uncertainty}
SCENES=${SCENES:-pockmarks pipeline random}
SEEDS=${SEEDS:-1 2 3 4 5}
SCALE=${SCALE:-small}
mkdir -p "$WORK"
echo -e "scene\tseed\tsubmaps\tTHU_opt\tTVU_opt\tgrid_opt\tTHU_dr\tTVU_dr\tgrid_dr\tmedTHU_opt\tmedTHU_dr\tunc_s\ttotal_s"
for scene in $SCENES; do
  for seed in $SEEDS; do
    survey="$WORK/$scene-$seed-$SCALE"
    out="$WORK/run-$scene-$seed-$SCALE${LABEL:+-$LABEL}"
    [ -f "$survey/sim.yaml" ] || "$BIN" simulate --scene "$scene" --seed "$seed" --scale "$SCALE" --out "$survey" >/dev/null
    args=(--set uncertainty.sound_speed_sigma=0 --set uncertainty.surface_sound_speed_sigma=0)
    for kv in ${SET:-}; do args+=(--set "$kv"); done
    case $scene in
      pockmarks) args+=(--config configs/pockmarks.yaml) ;;
      pipeline) args+=(--config configs/pipeline.yaml) ;;
      random)
        # The drawn sonar noise, as a vessel file would state it.
        while read -r key value; do
          case $key in
            range_noise_m:) args+=(--set "point_noise.range_sigma=$value") ;;
            range_noise_rel:) args+=(--set "point_noise.range_sigma_rel=$value") ;;
            angle_noise_deg:) args+=(--set "point_noise.beam_angle_sigma=$value") ;;
            depth_noise_m:) args+=(--set "point_noise.depth_sigma=$value") ;;
          esac
        done < "$survey/sim.yaml" ;;
    esac
    rm -rf "$out"
    "$BIN" run --survey "$survey" --out "$out" --quiet "${args[@]}" >/dev/null
    python3 - "$out/metrics.json" "$scene" "$seed" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); u = m["uncertainty"]
def cov(name):
    s = u[name]["soundings"]; g = u[name].get("grid", {})
    return [s["within_thu"], s["within_tvu"], g.get("within_tvu", float("nan"))]
o, d = cov("optimized"), cov("dead_reckoning")
med = [u["optimized"]["soundings"]["median_thu"], u["dead_reckoning"]["soundings"]["median_thu"]]
print("\t".join([sys.argv[2], sys.argv[3], str(m["submaps"])] + ["%.3f" % v for v in o + d] +
                ["%.2f" % v for v in med] + ["%.2f" % u["time_s"], "%.1f" % m["time_s"]["total"]]))
PY
  done
done
