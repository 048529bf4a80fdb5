#!/usr/bin/env bash
# A staged bathyslam run on a Slurm cluster (docs/architecture.md, "Staged runs"):
#   plan as one job; then, per round, register-pairs as a job array (--tasks array tasks, each
#   running --shards-per-task shards with GNU parallel inside the task) and solve as a job that
#   depends on the array (--dependency=afterok); again while solve writes another round.
# The work directory, --out and the survey must be on a file system every node sees, and the
# program at the same path on every node.
# usage: scripts/cluster/slurm_array.sh --survey S --work W --out OUT [--config C] [--set k=v]...
#          [--tasks T (4)] [--shards-per-task K (1)] [--bin PATH] [--sbatch "extra options"]
set -euo pipefail
BIN=${BATHYSLAM_BIN:-$(cd "$(dirname "$0")/../.." && pwd)/build/bin/bathyslam}
TASKS=4 PER_TASK=1 SURVEY="" WORK="" OUT="" EXTRA="" PLAN_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --survey) SURVEY=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --config) PLAN_ARGS+=(--config "$2"); shift 2 ;;
    --set) PLAN_ARGS+=(--set "$2"); shift 2 ;;
    --tasks) TASKS=$2; shift 2 ;;
    --shards-per-task) PER_TASK=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --sbatch) EXTRA=$2; shift 2 ;;
    *) echo "slurm_array.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$SURVEY" ] && [ -n "$WORK" ] && [ -n "$OUT" ] || {
  echo "usage: slurm_array.sh --survey S --work W --out OUT [--tasks T] [--shards-per-task K]" >&2
  exit 2
}
command -v sbatch >/dev/null || { echo "slurm_array.sh: sbatch not found (scripts/deps.sh --cluster)" >&2; exit 2; }
[ "$PER_TASK" -gt 1 ] && ! command -v parallel >/dev/null && {
  echo "slurm_array.sh: GNU parallel not found (scripts/deps.sh --cluster)" >&2; exit 2; }
SHARDS=$((TASKS * PER_TASK))
mkdir -p "$(dirname "$WORK")"
LOGS=$(cd "$(dirname "$WORK")" && pwd)/$(basename "$WORK").slurm-logs
mkdir -p "$LOGS"
# shellcheck disable=SC2086
SB=(sbatch --parsable --output="$LOGS/%x-%A_%a.out" $EXTRA)
latest() { ls "$WORK/rounds" | sort | tail -1; }

printf -v plan_cmd '%q ' "$BIN" plan --survey "$SURVEY" --work "$WORK" --quiet "${PLAN_ARGS[@]}"
"${SB[@]}" --job-name=bs-plan --wait --wrap "$plan_cmd" >/dev/null
while true; do
  round=$(latest)
  # Array task t runs shards t*K .. t*K+K-1 of N (GNU parallel inside the task when K > 1).
  printf -v reg_cmd 'first=$((SLURM_ARRAY_TASK_ID * %d)); seq $first $((first + %d - 1)) | parallel --halt now,fail=1 -j %d %q register-pairs --work %q --shard {}/%d --quiet' \
    "$PER_TASK" "$PER_TASK" "$PER_TASK" "$BIN" "$WORK" "$SHARDS"
  [ "$PER_TASK" -eq 1 ] &&
    printf -v reg_cmd '%q register-pairs --work %q --shard "$SLURM_ARRAY_TASK_ID"/%d --quiet' "$BIN" "$WORK" "$SHARDS"
  array=$("${SB[@]}" --job-name="bs-register-$round" --array="0-$((TASKS - 1))" --wrap "$reg_cmd")
  printf -v solve_cmd '%q solve --work %q --out %q --quiet' "$BIN" "$WORK" "$OUT"
  "${SB[@]}" --job-name="bs-solve-$round" --dependency="afterok:${array%%;*}" \
    --kill-on-invalid-dep=yes --wait --wrap "$solve_cmd" >/dev/null || {
    echo "slurm_array.sh: round $round failed (logs in $LOGS)" >&2
    exit 1
  }
  [ "$(latest)" = "$round" ] && break  # solve exported instead of writing another round
done
echo "slurm_array.sh: $((10#$round + 1)) rounds over $SHARDS shards; result in $OUT"
