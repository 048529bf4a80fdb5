# Shared by the cluster ctest cases: a small simulated survey and `run`'s answer on it.
# Sets SURVEY, RUN_OUT, SETS (the plan/run overrides) under $TMP.
# Larger submaps than the default (9 instead of 27 on this survey): fewer rounds, same code.
SETS=(--set submaps.max_length=600 --set submaps.max_pings=2000)
reference_run() {
  SURVEY=$TMP/survey
  RUN_OUT=$TMP/run
  "$BIN" simulate --scene pockmarks --seed 101 --scale small --out "$SURVEY" >/dev/null
  "$BIN" run --survey "$SURVEY" --out "$RUN_OUT" --quiet "${SETS[@]}" >/dev/null 2>&1
}
