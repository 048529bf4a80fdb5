#!/usr/bin/env bash
# Generalisation benchmark: ONE configuration (by default none: `run` derives its settings
# from each survey) over surveys nobody tuned for — random scenes (seabed, sonar, platform,
# pattern and dead-reckoning errors drawn from the seed, docs/simulator.md), real seabed
# grids from ../shared/data/seabed, and the pockmarks and pipeline scenes on seeds 1-10.
# Writes one row per survey and the distribution of the nav ATE ratio.
#
# Usage: bench/generalisation.sh [--config FILE] [--set key=value ...]
# Environment:
#   RANDOM_SEEDS   random-scene seeds              (default "1 2 3 4 5 6 7 8 9 10")
#   SCENE_SEEDS    pockmarks / pipeline seeds      (default "1 2 3 4 5 6 7 8 9 10")
#   SCENES         scenes run on SCENE_SEEDS       (default "pockmarks pipeline")
#   SCALE          scale of every survey           (default full)
#   DEMS           seabed grids for dem: scenes    (default both files in $BATHYSLAM_DATA/seabed)
#   BENCH_DIR      work directory                  (default bench/out/generalisation)
#   LABEL          name of this configuration in the table (default "derived")
# Development and reporting seeds must differ: tune on e.g. RANDOM_SEEDS="101 102 ...",
# report on the defaults (docs/results.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh >/dev/null
[ -n "${NO_BUILD:-}" ] || cmake --build "${BUILD_DIR:-build}" --target bathyslam -j "$(nproc)" >/dev/null
BIN=${BUILD_DIR:-build}/bin/bathyslam
WORK=${BENCH_DIR:-bench/out/generalisation}
DATA=${BATHYSLAM_DATA:-../shared/data}
RANDOM_SEEDS=${RANDOM_SEEDS:-1 2 3 4 5 6 7 8 9 10}
SCENE_SEEDS=${SCENE_SEEDS:-1 2 3 4 5 6 7 8 9 10}
SCALE=${SCALE:-full}
DEMS=${DEMS-$DATA/seabed/noaa_f00788_puget_sound_8m.tif $DATA/seabed/navo_jd211_bering_strait_2m.bag}
LABEL=${LABEL:-derived}
RUN_ARGS=("$@")
mkdir -p "$WORK/surveys" "$WORK/runs-$LABEL"
ROWS="$WORK/rows-$LABEL.tsv"
: > "$ROWS"

surveys=()
for s in $RANDOM_SEEDS; do surveys+=("random:$s"); done
i=0
for f in $DEMS; do i=$((i + 1)); [ -f "$f" ] && surveys+=("dem:$f:$i"); done
SCENES=${SCENES:-pockmarks pipeline}
for s in $SCENE_SEEDS; do for sc in $SCENES; do surveys+=("$sc:$s"); done; done

for sv in "${surveys[@]}"; do
  case "$sv" in
    dem:*) scene="dem:$(echo "$sv" | cut -d: -f2)"; seed=$(echo "$sv" | cut -d: -f3)
           name="dem-$(basename "$(echo "$sv" | cut -d: -f2)" | cut -d_ -f1-2)-$seed" ;;
    *) scene=${sv%%:*}; seed=${sv##*:}; name="$scene-$seed" ;;
  esac
  dir="$WORK/surveys/$SCALE-$name"
  if [ ! -f "$dir/sim.yaml" ]; then
    "$BIN" simulate --scene "$scene" --seed "$seed" --scale "$SCALE" --out "$dir" > "$dir.sim.log" 2>&1 ||
      { echo "simulate failed: $sv (see $dir.sim.log)"; continue; }
  fi
  out="$WORK/runs-$LABEL/$name"
  rm -rf "$out"
  start=$(date +%s%N)
  if ! /usr/bin/time -f "%M" -o "$WORK/rss.txt" "$BIN" run --survey "$dir" --out "$out" --quiet \
      "${RUN_ARGS[@]}" > "$out.log" 2>&1; then
    echo "run failed: $name (see $out.log)"
    printf '%s\tFAILED\n' "$name" >> "$ROWS"
    continue
  fi
  wall=$(( ($(date +%s%N) - start) / 1000000 ))e-3
  python3 - "$out/metrics.json" "$dir/sim.yaml" "$name" "$wall" "$(cat "$WORK/rss.txt")" >> "$ROWS" <<'PY'
import json, sys, re
m = json.load(open(sys.argv[1])); name, wall, rss = sys.argv[3], float(sys.argv[4]), int(sys.argv[5])
sim = open(sys.argv[2]).read()
def drawn(key):
    g = re.search(r'^\s+%s: (.*)$' % key, sim, re.M)
    return g.group(1) if g else ''
seabed = drawn('seabed') or name.split('-')[0]
platform = drawn('platform') or ('auv' if name.startswith('pockmarks') else 'ship')
dr, opt, gt = m['maps']['dead_reckoning'], m['maps']['optimized'], m['maps'].get('ground_truth', {})
nees = m.get('factor_nees', {}).get('mean', float('nan'))
decision = m.get('solution_check', {}).get('decision', '')
floor = gt.get('consistency_rms', float('nan'))
# The refinement (when it ran): the submap graph's result of the same run, whether the
# refined trajectory was kept, its DVL scale error estimate against the simulated one.
g, ref = m['maps'].get('submap_graph'), m.get('refinement', {})
truth_scale = ref.get('truth', {}).get('dvl_scale_error', float('nan'))
extra = ['-', '-', '-', '-']
if g and ref.get('ran'):
    extra = ['%.3f' % g['nav_ate_rms'], '%.3f' % (g['consistency_rms'] / floor),
             'kept' if ref['acceptance']['used'] else 'rejected',
             '%.3f / %.3f' % (100 * ref['estimate']['dvl_scale_error'], 100 * truth_scale)]
print('\t'.join(str(x) for x in [name, seabed, platform, '%.3f' % dr['nav_ate_rms'], '%.3f' % opt['nav_ate_rms'],
      '%.3f' % (opt['nav_ate_rms'] / dr['nav_ate_rms']), '%.3f' % (opt['consistency_rms'] / floor),
      '%d/%d' % (m['pairs_accepted'], m['pairs']), '%.2f' % nees, decision, '%.1f' % wall, '%d' % (rss // 1024)] + extra))
PY
  tail -1 "$ROWS"
done

python3 - "$ROWS" "$LABEL" "$SCALE" > "$WORK/table-$LABEL.md" <<'PY'
import sys, statistics
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1]) if l.strip()]
ok = [r for r in rows if len(r) > 2]
print('Configuration: %s; scale %s; %d surveys (%d failed to run)\n' % (sys.argv[2], sys.argv[3], len(rows), len(rows) - len(ok)))
print('| survey | seabed | platform | DR nav ATE [m] | nav ATE [m] | ratio | consistency / floor | pairs accepted | factor NEES mean | check | time [s] | peak RSS [MB] | submap graph nav ATE [m] | graph consistency / floor | refinement | DVL scale error est / truth [%] |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
for r in rows:
    print('| ' + ' | '.join(r) + ' |' if len(r) > 2 else '| %s | run failed |' % r[0])
def q(v, p):
    v = sorted(v); k = (len(v) - 1) * p; f = int(k); c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)
ratio = [float(r[5]) for r in ok]
cons = [float(r[6]) for r in ok]
nees = [float(r[8]) for r in ok if r[8] != 'nan']
if ratio:
    print('\n| | median | 90th percentile | worst |\n|---|---|---|---|')
    print('| nav ATE ratio (result / DR) | %.3f | %.3f | %.3f |' % (statistics.median(ratio), q(ratio, 0.9), max(ratio)))
    print('| consistency / floor | %.3f | %.3f | %.3f |' % (statistics.median(cons), q(cons, 0.9), max(cons)))
    print('\nWorse than dead reckoning: %d of %d surveys. Factor NEES mean in [2, 8]: %d of %d surveys with accepted pairs.' % (
        sum(1 for x in ratio if x > 1.0), len(ratio), sum(1 for x in nees if 2 <= x <= 8), len(nees)))
    for scene in ('pockmarks', 'pipeline'):
        rs = [float(r[5]) for r in ok if r[0].startswith(scene + '-')]
        if rs: print('%s: ratio <= 0.25 on %d of %d seeds (worst %.3f).' % (scene, sum(1 for x in rs if x <= 0.25), len(rs), max(rs)))
PY
cat "$WORK/table-$LABEL.md"
