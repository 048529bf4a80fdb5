#!/usr/bin/env bash
# Installs the Debian 12 packages bathyslam needs, only those missing. Idempotent.
# usage: scripts/deps.sh [--tests] [--cluster]
set -euo pipefail
PACKAGES=(
  cmake make g++ pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev
  libpcl-dev libopenmpi-dev
  libgeographiclib-dev libyaml-cpp-dev libgdal-dev
  libnanoflann-dev libtbb-dev libcli11-dev libgtest-dev
  time  # /usr/bin/time -v: peak RSS in bench/ and scripts/
)
# With --tests also what only the test suite needs: the report_in_chromium test opens
# report.html in headless Chromium, and the format check needs clang-format
# (scripts/test.sh asks for these; the demo does not).
# With --cluster what the staged runs on cluster engines need (scripts/cluster/, and the ctest
# cases labelled `cluster`): Slurm (slurmctld, slurmd, sbatch), munge and GNU parallel.
for arg in "$@"; do
  case "$arg" in
    --tests) PACKAGES+=(chromium python3 clang-format) ;;
    --cluster) PACKAGES+=(slurm-wlm munge parallel) ;;
    *) echo "deps: unknown option $arg (--tests, --cluster)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
