#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, AddressSanitizer + UBSan) in build-fuzz/ and runs each
# for a fixed number of executions: the three vendor readers (seeded with the real sample
# files, read in place), the interchange CSV survey, the binary pings (pings.bin), the YAML
# configuration (seeded with configs/*.yaml) and the g2o reader (seeded with small shared graphs).
# Usage: scripts/fuzz.sh [executions per target, default 200000] [target ...]
#   env MAX_LEN: input size cap (default 4096 bytes: ~10x the executions of 128 KiB); BATHYSLAM_DATA: shared data folder.
# Exit status 0: no finding; crashes land in $BUILD_DIR/crashes.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-200000}
shift || true
BUILD_DIR=${BUILD_DIR:-build-fuzz}
DATA=${BATHYSLAM_DATA:-../shared/data}
ALL=(kongsberg_all kmall gsf xtf survey_csv pings_bin config_yaml g2o)
if [ $# -gt 0 ]; then TARGETS=("$@"); else TARGETS=("${ALL[@]}"); fi
# clang's libFuzzer runtime (Debian 12): clang-14 and libclang-rt-14-dev.
if ! command -v clang++ >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null |
    grep -q "install ok installed"; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang-14 \
    libclang-rt-14-dev
fi
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBATHYSLAM_BUILD_FUZZERS=ON -DBATHYSLAM_BUILD_TESTS=OFF -DBATHYSLAM_BUILD_BENCH=OFF \
    -DBATHYSLAM_WITH_PCL=OFF
fi
cmake --build "$BUILD_DIR" --target "${TARGETS[@]/#/fuzz_}" -j "${JOBS:-2}"

# Small text seeds written here (nothing committed): a two-file survey split at a form feed,
# and one-line g2o / YAML fragments.
SEEDS=$BUILD_DIR/seeds
mkdir -p "$SEEDS/survey_csv" "$SEEDS/config_yaml" "$SEEDS/g2o"
printf 'time,x,y,depth,heading\n0,0,0,10,0\n1,1,0,10,0\n2,2,0,10,0\n\fping,time,beam,along,across,depth,flag\n1,0.5,0,0,-5,20,0\n1,0.5,1,0,5,20,0\n2,1.5,0,0,-5,20,0\n' \
  > "$SEEDS/survey_csv/small"
printf '\xef\xbb\xbftime,lat,lon,depth,heading,roll,pitch\n1600000000,51.1,2.9,0,10,0,0\n1600000001,51.10001,2.9,0,10,0,0\n\fping,time,beam,along,across,depth\n7,1600000000.5,3,0.1,-40,12,0\n' \
  > "$SEEDS/survey_csv/latlon"
mkdir -p "$SEEDS/pings_bin"  # two pings of two and one beams (docs/formats.md, pings.bin)
printf 'BSLMPNGS\x01\0\0\0\0\0\0\0\x02\0\0\0\0\0\0\0\x03\0\0\0\0\0\0\0''\x01\0\0\0\0\0\0\0\0\0\0\0\0\x20\x59\x40\x02\0\0\0''\0\0\0\0\0\0\0\0\0\0\x20\xc1\0\0\xa0\x41''\x01\0\0\0\0\0\0\0\0\0\x20\x41\0\0\xa0\x41''\x02\0\0\0\0\0\0\0\0\0\0\0\0\x60\x59\x40\x01\0\0\0''\0\0\x01\0\0\0\0\0\0\0\x20\xc1\0\0\xa8\x41' \
  > "$SEEDS/pings_bin/small"
printf 'registration.method=icp' > "$SEEDS/config_yaml/set"
printf 'num_threads: 4\nregistration:\n  method: gicp\n  max_iterations: 30\n' > "$SEEDS/config_yaml/small"
printf 'VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\nEDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\nFIX 0\n' \
  > "$SEEDS/g2o/tiny"
printf 'VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 2 1 0 0 0 0 0.7071067811865476 0.7071067811865476\nEDGE_SE3:QUAT 0 2 1 0 0 0 0 0 1 100 0 0 30 0 0 100 0 0 30 0 100 0 0 30 1 0 0 1 0 1\n' \
  > "$SEEDS/g2o/cross_terms"

seeds_of() {
  case $1 in
    kongsberg_all) echo "$DATA/mbes/kongsberg-all" ;;
    kmall) echo "$DATA/mbes/kongsberg-kmall" ;;
    gsf) echo "$DATA/mbes/gsf" ;;
    xtf) echo "$DATA/mbes/xtf" ;;
    survey_csv) echo "$SEEDS/survey_csv" ;;
    pings_bin) echo "$SEEDS/pings_bin" ;;
    config_yaml) echo "$SEEDS/config_yaml configs" ;;
    g2o) echo "$SEEDS/g2o" ;;
  esac
}
for name in "${TARGETS[@]}"; do
  corpus=$BUILD_DIR/corpus/$name  # new inputs go here; the seed folders are only read
  mkdir -p "$corpus" "$BUILD_DIR/crashes"
  seeds=()
  for s in $(seeds_of "$name"); do
    if [ -d "$s" ]; then seeds+=("$s"); else echo "fuzz.sh: no seeds at $s (set BATHYSLAM_DATA)"; fi
  done
  echo "== fuzz_$name for $RUNS executions"
  "$BUILD_DIR/bin/fuzz_$name" -runs="$RUNS" -max_len="${MAX_LEN:-4096}" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$BUILD_DIR/crashes/$name-" \
    "$corpus" "${seeds[@]}"
done
echo "fuzz.sh: no finding in ${TARGETS[*]}"
