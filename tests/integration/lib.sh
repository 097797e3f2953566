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
    wait_for "grep -q listening '$3' || ! kill -0 $LEARNER 2>/dev/null" 60 || fail "learner did not start"
    kill -0 "$LEARNER" 2>/dev/null && return 0
    grep -q "Address already in use" "$3" || fail "learner exited at start"
    PORT=$((20000 + RANDOM % 12000))
    EP="tcp://127.0.0.1:$PORT"
  done
  fail "no free port for the learner"
}
start_worker() {  # start_worker ID LOG
  "$BIN/fishrl-worker" --connect "$EP" --id "$1" --heartbeat-ms 200 >>"$2" 2>&1 &
  PIDS+=("$!")
  LAST_WORKER=$!
}
