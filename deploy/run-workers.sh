#!/usr/bin/env bash
# On another machine: N workers (default one per core) for a learner elsewhere; Ctrl-C stops them.
#   deploy/run-workers.sh tcp://LEARNER_HOST:PORT [N] [BIN_DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
EP=${1:?usage: run-workers.sh tcp://LEARNER_HOST:PORT [N] [BIN_DIR]}
N=${2:-$(nproc)}
BIN=${3:-$ROOT/build/bin}
export OPENBLAS_NUM_THREADS=1
mkdir -p "$ROOT/runs/worker-logs"
pids=()
trap 'kill -TERM "${pids[@]}" 2>/dev/null; wait; exit 130' INT TERM
for i in $(seq "$N"); do
  "$BIN/fishrl-worker" --connect "$EP" --id "$(hostname)-w$i" --persist >"$ROOT/runs/worker-logs/w$i.log" 2>&1 &
  pids+=($!)
done
echo "[run-workers] $N workers for $EP; logs in runs/worker-logs/" >&2
wait
