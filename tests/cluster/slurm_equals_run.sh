#!/usr/bin/env bash
# ctest cluster_slurm: a single-node Slurm on localhost (munged with its own key, slurmctld and
# slurmd with a throw-away slurm.conf, all under WORK_DIR), the staged pipeline submitted by
# scripts/cluster/slurm_array.sh as job arrays over 4 shards (2 array tasks x 2 shards each, GNU
# parallel inside a task), checked against `run`'s nav_corrected.csv within 1 cm. Everything is
# torn down on exit, failure included. Needs root (the daemons run as root). Skipped (77)
# without slurm-wlm, munge or GNU parallel.
# usage: slurm_equals_run.sh BIN SOURCE_DIR WORK_DIR
set -euo pipefail
BIN=$1 SRC=$2 TMP=$3
for c in slurmctld slurmd sbatch munged parallel; do
  if ! command -v "$c" >/dev/null; then
    echo "SKIPPED: $c is not installed (scripts/deps.sh --cluster installs slurm-wlm, munge, parallel)"
    exit 77
  fi
done
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: the throw-away Slurm needs root"
  exit 77
fi
rm -rf "$TMP" && mkdir -p "$TMP"
S=$TMP/slurm
mkdir -p "$S/state" "$S/spool"
PIDS=()
teardown() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
}
trap teardown EXIT
on_failure() {
  echo "--- slurmctld.log"; tail -20 "$S/slurmctld.log" 2>/dev/null || true
  echo "--- slurmd.log"; tail -20 "$S/slurmd.log" 2>/dev/null || true
  echo "--- job logs"; tail -5 "$TMP"/work.slurm-logs/* 2>/dev/null || true
}
trap 'on_failure' ERR

# munged with a key of its own, on its own socket.
dd if=/dev/urandom of="$S/munge.key" bs=1024 count=1 status=none
chmod 400 "$S/munge.key"
munged --force --foreground --key-file="$S/munge.key" --socket="$S/munge.sock" \
  --pid-file="$S/munged.pid" --log-file="$S/munged.log" --seed-file="$S/munged.seed" >"$S/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$S/munge.sock" ] && break; sleep 0.1; done

# Two free TCP ports for slurmctld and slurmd.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
CPUS=$(nproc)
cat > "$S/slurm.conf" <<CONF
ClusterName=bathyslam-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$S/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MessageTimeout=30
NodeName=bstest NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=test Nodes=bstest Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
export SLURM_CONF=$S/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$S/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -N bstest -f "$SLURM_CONF" >"$S/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed)' && break
  sleep 0.2
done
sinfo -h -o '%P %T %D' | grep -qE 'idle|mixed' || { echo "Slurm did not come up"; false; }

. "$SRC/tests/cluster/common.sh"
reference_run
"$SRC/scripts/cluster/slurm_array.sh" --bin "$BIN" --survey "$SURVEY" --work "$TMP/work" \
  --out "$TMP/staged" --tasks 2 --shards-per-task 2 "${SETS[@]}"
python3 "$SRC/tests/cluster/compare_nav.py" "$RUN_OUT/nav_corrected.csv" "$TMP/staged/nav_corrected.csv" 0.01
cmp "$RUN_OUT/nav_corrected.csv" "$TMP/staged/nav_corrected.csv" && echo "nav_corrected.csv identical to run's"
