#!/usr/bin/env bash
# A staged bathyslam run with GNU parallel (docs/architecture.md, "Staged runs"): plan, then per
# round register-pairs over --shards shards, --jobs at a time, then solve; again while solve
# writes another round. With --ssh LOGINS (GNU parallel's --sshlogin list, e.g.
# "4/node1,4/node2,:") the shards run on those machines; the work directory, --out and the
# survey must then be on a file system they all see, at the same path, and the program too.
# usage: scripts/cluster/parallel.sh --survey S --work W --out OUT [--config C] [--set k=v]...
#          [--shards N (4)] [--jobs J (cores)] [--ssh LOGINS] [--bin PATH]
set -euo pipefail
BIN=${BATHYSLAM_BIN:-$(cd "$(dirname "$0")/../.." && pwd)/build/bin/bathyslam}
SHARDS=4 JOBS="" SSH="" SURVEY="" WORK="" OUT="" PLAN_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --survey) SURVEY=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --config) PLAN_ARGS+=(--config "$2"); shift 2 ;;
    --set) PLAN_ARGS+=(--set "$2"); shift 2 ;;
    --shards) SHARDS=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --ssh) SSH=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    *) echo "parallel.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$SURVEY" ] && [ -n "$WORK" ] && [ -n "$OUT" ] || {
  echo "usage: parallel.sh --survey S --work W --out OUT [--shards N] [--jobs J] [--ssh LOGINS]" >&2
  exit 2
}
command -v parallel >/dev/null || { echo "parallel.sh: GNU parallel not found (scripts/deps.sh --cluster)" >&2; exit 2; }
PAR=(parallel --will-cite --halt now,fail=1)
[ -n "$JOBS" ] && PAR+=(-j "$JOBS")
[ -n "$SSH" ] && PAR+=(--sshlogin "$SSH" --workdir .)
latest() { ls "$WORK/rounds" | sort | tail -1; }

"$BIN" plan --survey "$SURVEY" --work "$WORK" --quiet "${PLAN_ARGS[@]}" >/dev/null
while true; do
  round=$(latest)
  seq 0 $((SHARDS - 1)) | "${PAR[@]}" "$BIN" register-pairs --work "$WORK" --shard "{}/$SHARDS" --quiet
  "$BIN" solve --work "$WORK" --out "$OUT" --quiet >/dev/null
  [ "$(latest)" = "$round" ] && break  # solve exported instead of writing another round
done
echo "parallel.sh: $((10#$round + 1)) rounds over $SHARDS shards; result in $OUT"
