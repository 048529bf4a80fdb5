#!/usr/bin/env bash
# ctest cluster_parallel: scripts/cluster/parallel.sh over 4 shards reproduces `run`'s
# nav_corrected.csv within 1 cm (bit for bit in practice). Skipped (77) without GNU parallel.
# usage: parallel_equals_run.sh BIN SOURCE_DIR WORK_DIR
set -euo pipefail
BIN=$1 SRC=$2 TMP=$3
if ! command -v parallel >/dev/null; then
  echo "SKIPPED: GNU parallel is not installed (scripts/deps.sh --cluster installs it)"
  exit 77
fi
rm -rf "$TMP" && mkdir -p "$TMP"
. "$SRC/tests/cluster/common.sh"
reference_run
"$SRC/scripts/cluster/parallel.sh" --bin "$BIN" --survey "$SURVEY" --work "$TMP/work" \
  --out "$TMP/staged" --shards 4 --jobs 2 "${SETS[@]}" 2>/dev/null
python3 "$SRC/tests/cluster/compare_nav.py" "$RUN_OUT/nav_corrected.csv" "$TMP/staged/nav_corrected.csv" 0.01
cmp "$RUN_OUT/nav_corrected.csv" "$TMP/staged/nav_corrected.csv" && echo "nav_corrected.csv identical to run's"
