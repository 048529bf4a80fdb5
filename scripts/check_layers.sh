#!/usr/bin/env bash
# Include direction in libslam/: every module has a layer (docs/architecture.md, "Layers");
# a file may include its own module and modules of lower layers only. Prints every upward or
# sideways include (file:line) and exits 1 if there is any; a module not in the table fails too.
set -euo pipefail
cd "$(dirname "$0")/../libslam"
declare -A LAYER=(
  [core]=0 [spatial]=0 [overlap]=0
  [io]=1 [submap]=1 [posegraph]=1 [eval]=1 [registration]=1
  [sim]=2 [filters]=2 [mapping]=2 [coarse]=2 [refine]=2
  [uncertainty]=3
  [config]=4
  [pipeline]=5
  [compare]=6 [report]=6 [staged]=6
)
bad=0
for dir in */; do
  m=${dir%/}
  if [ -z "${LAYER[$m]+x}" ]; then
    echo "layers: libslam/$m/ has no layer in scripts/check_layers.sh" >&2
    bad=1
    continue
  fi
  while IFS=: read -r file line dep; do
    [ "$dep" = "$m" ] && continue
    if [ -z "${LAYER[$dep]+x}" ] || [ "${LAYER[$dep]}" -ge "${LAYER[$m]}" ]; then
      echo "layers: libslam/$file:$line includes $dep/ (layer ${LAYER[$dep]:-?}) from $m/ (layer ${LAYER[$m]})" >&2
      bad=1
    fi
  done < <(grep -rnoE '^#include "[a-z_]+/' "$m" | sed -E 's|^([^:]+):([0-9]+):#include "([a-z_]+)/|\1:\2:\3|')
done
[ $bad -eq 0 ] && echo "layers: every include in libslam/ points to a lower layer"
exit $bad
