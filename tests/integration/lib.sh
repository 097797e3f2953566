# Helpers for the integration scripts: a private run dir, a free-ish port, waiting, cleanup.
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d /tmp/fishrl-it.XXXXXX)
# Below Linux's ephemeral range (32768-60999), so no outgoing connection holds it; retried if taken.
PORT=$((20000 + RANDOM % 12000))
EP="tcp://127.0.0.1:$PORT"
PIDS=()
cleanup() {
  for p in "${PIDS[@]:-}"; do [[ -n "$p" ]] && kill -9 "$p" 2>/dev/null || true; done
  [[ "${KEEP:-0}" == 1 ]] || rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$WORK"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }
# wait_for CMD TIMEOUT_S: polls every 0.1 s
wait_for() {
  local cond=$1 t=$2 i=0
  while ! eval "$cond"; do
    sleep 0.1
    i=$((i + 1))
    ((i < t * 10)) || return 1
  done
}
start_learner() {  # start_learner CONFIG RUN_DIR LOG; LEARNER_BIN=fishrl-gaits runs the gait search instead
  local try
  for try in 1 2 3 4 5; do
    "$BIN/${LEARNER_BIN:-fishrl-learner}" --config "$1" --run-dir "$2" --bind "$EP" >"$3" 2>&1 &
    LEARNER=$!
    PIDS+=("$LEARNER")
    wait_for "grep -q listening '$3' 2>/dev/null || ! kill -0 $LEARNER 2>/dev/null" 60 || fail "learner did not start"
    kill -0 "$LEARNER" 2>/dev/null && return 0
    grep -q "Address already in use" "$3" || fail "learner exited at start"
    PORT=$((20000 + RANDOM % 12000))
    EP="tcp://127.0.0.1:$PORT"
  done
  fail "no free port for the learner"
}
start_worker() {  # start_worker ID LOG: a stock worker; it takes heartbeats and the rest from the learner
  "$BIN/fishrl-worker" --connect "$EP" --id "$1" >>"$2" 2>&1 &
  PIDS+=("$!")
  LAST_WORKER=$!
}
# tiny_quick_config DEST [SED_ARGS...]: the quick config (the main job) with tiny budgets for a whole-pipeline
# test: 16 cells (its refinement check at 32), the 20 observations of the paper (with pressures), a 2-gait grid
# then 2 generations of 2 CMA-ES gaits (the equal-budget stage),
# 100-step episodes, 1000-step PPO rounds and 2000
# steps; SED_ARGS edit further.
tiny_quick_config() {
  local dest=$1
  shift
  sed -e 's/^  max_steps: 200/  max_steps: 100/' \
      -e 's/resolution: [0-9]* /resolution: 16 /' -e 's/ pressure_sensors: false }/ }/' \
      -e 's/^  total_steps: .*/  total_steps: 2000/' \
      -e '/^  gait_search {/,/^  }/c\
  gait_search {\
    method: GRID\
    amplitude { min: 0 max: 0 }\
    amplitude { min: 0.02 max: 0.02 }\
    amplitude { min: 0.02 max: 0.03 points: 2 }\
    amplitude { min: 0 max: 0 }\
    omega { min: 12.5664 max: 12.5664 }\
    keep_best: 2\
    rank_by: RETURN\
    optimiser { budget: 4 lambda: 2 }\
  }' \
      -e 's/^  num_steps: 2000/  num_steps: 1000/' \
      "$@" "$SRC/deploy/configs/quick.pbtxt" >"$dest"
  grep -q "total_steps: " "$dest" && grep -q "points: 2 }" "$dest" && grep -q "max_steps: 100" "$dest" \
    && grep -q "resolution: 16 " "$dest" && grep -q "refine_factors: 2" "$dest" \
    || fail "quick.pbtxt changed shape: update tiny_quick_config in tests/integration/lib.sh"
}
