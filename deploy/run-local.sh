#!/usr/bin/env bash
# One machine: one learner and N workers (default one per core). Ctrl-C or SIGTERM stops them all;
# the learner flushes what it accepted first. Exit code is the learner's.
#   deploy/run-local.sh [--config FILE] [--run-dir DIR] [--resume] [--workers N] [--bind ENDPOINT] [--bin DIR]
# --resume continues the run in --run-dir (fishrl-learner --resume): a killed pipeline or PPO run goes on.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$ROOT/build/bin
CONFIG=""
RUN_DIR=""
WORKERS=$(nproc)
BIND=""
RESUME=0
while (($#)); do
  case "$1" in
    --config) CONFIG=$2; shift 2 ;;
    --run-dir) RUN_DIR=$2; shift 2 ;;
    --workers) WORKERS=$2; shift 2 ;;
    --bind) BIND=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --resume) RESUME=1; shift ;;
    -h|--help) sed -n 2,6p "$0"; exit 0 ;;
    *) echo "run-local.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$BIN/fishrl-learner" ]] || { echo "no fishrl-learner in $BIN: build first (deploy/setup.sh build)" >&2; exit 2; }
[[ "$WORKERS" =~ ^[0-9]+$ && "$WORKERS" -ge 1 ]] || { echo "--workers must be a positive integer" >&2; exit 2; }
((RESUME)) && [[ -z "$RUN_DIR" ]] && { echo "--resume needs --run-dir DIR" >&2; exit 2; }
RUN_DIR=${RUN_DIR:-$ROOT/runs/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$RUN_DIR/logs"
# Each invocation's learner log is logs/learner.log; an earlier one's is kept beside it.
[[ -f "$RUN_DIR/logs/learner.log" ]] && mv "$RUN_DIR/logs/learner.log" "$RUN_DIR/logs/learner-$(date +%Y%m%d-%H%M%S).log"
BIND=${BIND:-tcp://127.0.0.1:$((20000 + RANDOM % 12000))}  # below the ephemeral port range
export OPENBLAS_NUM_THREADS=1

if ((RESUME)); then args=(--resume "$RUN_DIR" --bind "$BIND"); else args=(--run-dir "$RUN_DIR" --bind "$BIND"); fi
[[ -n "$CONFIG" ]] && args+=(--config "$CONFIG")
"$BIN/fishrl-learner" "${args[@]}" 2> >(tee "$RUN_DIR/logs/learner.log" >&2) &
LEARNER=$!
WPIDS=()
stop_all() {
  trap - INT TERM
  echo "[run-local] stopping learner and $WORKERS workers" >&2
  kill -TERM "$LEARNER" 2>/dev/null || true
  wait "$LEARNER" 2>/dev/null || true
  for p in "${WPIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  exit 130
}
trap stop_all INT TERM
for _ in $(seq 50); do grep -q listening "$RUN_DIR/logs/learner.log" 2>/dev/null && break; kill -0 $LEARNER 2>/dev/null || break; sleep 0.2; done
for i in $(seq "$WORKERS"); do
  "$BIN/fishrl-worker" --connect "$BIND" --id "$(hostname)-w$i" >"$RUN_DIR/logs/worker-$i.log" 2>&1 &
  WPIDS+=($!)
done
echo "[run-local] learner on $BIND with $WORKERS workers; run dir $RUN_DIR (worker logs in logs/)" >&2
rc=0
wait "$LEARNER" || rc=$?
for p in "${WPIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
wait 2>/dev/null || true
echo "[run-local] done (exit $rc); results in $RUN_DIR" >&2
exit $rc
