#!/usr/bin/env bash
# One fishrl run on a Slurm allocation: the learner in the batch step (the first node), one worker per
# allocated CPU on every node through srun. The run directory must be on storage every node sees only for
# the learner (workers hold no state); logs go to RUN_DIR/logs/. The learner always starts with --resume, so
# a requeued job (node failure, preemption, `scontrol requeue`) or a resubmission of the same command continues
# the run where it stopped: PPO from its last checkpoint, a pipeline or gait search without redoing finished
# gaits, BC or evaluations.
#
#   sbatch [--nodes N] [--ntasks M] deploy/slurm/fishrl.sbatch --config FILE --run-dir DIR [--bin DIR] [--port P]
#   a study, one array task per config x seed (deploy/slurm/submit-study.sh computes the array):
#   sbatch --array=0-K deploy/slurm/fishrl.sbatch --study-out DIR --seeds S [--bin DIR] CONFIG...
#
# --bin: the fishrl executables (default: FISHRL_BIN, else where `fishrl-learner` is on PATH, else
# SUBMIT_DIR/build/bin). --port: the learner's TCP port (default: from the job id, 20000-31999).
# --server-key LEARNER.pub --key WORKERS.key: the workers' CURVE keys, for a config with network.curve.
#SBATCH --job-name=fishrl
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=fishrl-%x-%j.out
set -uo pipefail

die() { echo "fishrl.sbatch: $*" >&2; exit 2; }
CONFIG="" RUN_DIR="" STUDY_OUT="" SEEDS=1 BIN=${FISHRL_BIN:-} PORT="" CURVE=()
CONFIGS=()
while (($#)); do
  case "$1" in
    --config) CONFIG=$2; shift 2 ;;
    --run-dir) RUN_DIR=$2; shift 2 ;;
    --study-out) STUDY_OUT=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --port) PORT=$2; shift 2 ;;
    --server-key|--key) CURVE+=("$1" "$2"); shift 2 ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) CONFIGS+=("$1"); shift ;;
  esac
done
[[ -n "${SLURM_JOB_ID:-}" ]] || die "not inside a Slurm job: submit with sbatch"
if [[ -z "$BIN" ]]; then
  if command -v fishrl-learner >/dev/null; then BIN=$(dirname "$(command -v fishrl-learner)")
  else BIN=${SLURM_SUBMIT_DIR:-.}/build/bin; fi
fi
[[ -x "$BIN/fishrl-learner" && -x "$BIN/fishrl-worker" ]] || die "no fishrl-learner/fishrl-worker in $BIN (--bin DIR)"

# A study's array task: its config and seed, and the run directory run-study.sh would use (OUT/name/seedK).
if [[ -n "$STUDY_OUT" ]]; then
  [[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || die "--study-out needs an array job (sbatch --array=0-K)"
  [[ "$SEEDS" =~ ^[1-9][0-9]*$ ]] || die "--seeds must be a positive integer"
  ((${#CONFIGS[@]})) || die "--study-out needs the study's configs"
  i=$SLURM_ARRAY_TASK_ID
  ((i < ${#CONFIGS[@]} * SEEDS)) || die "array task $i beyond ${#CONFIGS[@]} configs x $SEEDS seeds"
  c=${CONFIGS[i / SEEDS]}
  s=$((i % SEEDS + 1))
  [[ -f "$c" ]] || die "config $c not found"
  name=$(sed -n 's/^name: *"\(.*\)".*/\1/p' "$c" | head -1)
  name=${name:-$(basename "$c" .pbtxt)}
  RUN_DIR=$STUDY_OUT/$name/seed$s
  mkdir -p "$RUN_DIR"
  CONFIG=$RUN_DIR/study-config.pbtxt
  if [[ ! -f "$CONFIG" ]]; then  # the seed is the config's top-level `seed:` line
    if grep -q '^seed:' "$c"; then sed "s/^seed:.*/seed: $s/" "$c" >"$CONFIG.tmp"
    else { echo "seed: $s"; cat "$c"; } >"$CONFIG.tmp"; fi
    mv "$CONFIG.tmp" "$CONFIG"
  fi
fi
[[ -n "$RUN_DIR" ]] || die "--run-dir DIR (or --study-out) is required"
[[ -n "$CONFIG" || -f "$RUN_DIR/config.pbtxt" ]] || die "--config FILE is required for a new run"
mkdir -p "$RUN_DIR/logs" || die "cannot create $RUN_DIR/logs"
if [[ -f "$RUN_DIR/summary.md" ]]; then  # a finished pipeline (its summary is the last thing written)
  echo "[fishrl.sbatch] $RUN_DIR finished before: nothing to do" >&2
  exit 0
fi

export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
PORT=${PORT:-$((20000 + (SLURM_JOB_ID * 31 + ${SLURM_ARRAY_TASK_ID:-0}) % 12000))}
HOST=$(hostname)
tag=${SLURM_JOB_ID}${SLURM_ARRAY_TASK_ID:+_$SLURM_ARRAY_TASK_ID}-r${SLURM_RESTART_COUNT:-0}
LOG=$RUN_DIR/logs/learner-$tag.log
args=(--resume "$RUN_DIR" --bind "tcp://0.0.0.0:$PORT")
[[ -n "$CONFIG" ]] && args+=(--config "$CONFIG")
echo "[fishrl.sbatch] job $tag on $HOST:$PORT, ${SLURM_NTASKS:-1} workers on ${SLURM_JOB_NODELIST:-$HOST}, run $RUN_DIR" >&2
"$BIN/fishrl-learner" "${args[@]}" >"$LOG" 2>&1 &
LEARNER=$!
WORKERS=""
# scancel, preemption and the end of the time limit send SIGTERM: the learner flushes what it accepted.
stop() {
  echo "[fishrl.sbatch] SIGTERM: stopping the learner (it flushes its capture and checkpoints)" >&2
  kill -TERM "$LEARNER" 2>/dev/null
  wait "$LEARNER" 2>/dev/null
  [[ -n "$WORKERS" ]] && kill -TERM "$WORKERS" 2>/dev/null
  exit 143
}
trap stop TERM INT
for _ in $(seq 300); do
  grep -q listening "$LOG" 2>/dev/null && break
  kill -0 "$LEARNER" 2>/dev/null || break
  sleep 0.2
done
if ! kill -0 "$LEARNER" 2>/dev/null; then
  wait "$LEARNER"; rc=$?
  echo "[fishrl.sbatch] the learner exited at start (code $rc): see $LOG" >&2
  tail -5 "$LOG" >&2
  exit $rc
fi
# Workers: one task per allocated CPU, named host-job-task; they leave on the learner's Shutdown.
srun --ntasks="${SLURM_NTASKS:-1}" --cpus-per-task=1 --kill-on-bad-exit=0 \
  --output="$RUN_DIR/logs/worker-$tag-%t.log" \
  bash -c 'w=$0 ep=$1 t=$2; shift 2; exec "$w" --connect "$ep" --id "$(hostname)-$t-$SLURM_PROCID" "$@"' \
  "$BIN/fishrl-worker" "tcp://$HOST:$PORT" "$tag" "${CURVE[@]}" &
WORKERS=$!
wait "$LEARNER"; rc=$?
echo "[fishrl.sbatch] learner exited with code $rc ($(grep -c . "$RUN_DIR/episodes.csv" 2>/dev/null || echo 0) lines in episodes.csv)" >&2
# Workers exit on Shutdown; give them a moment, then end the step.
for _ in $(seq 50); do kill -0 "$WORKERS" 2>/dev/null || break; sleep 0.2; done
kill -TERM "$WORKERS" 2>/dev/null
wait "$WORKERS" 2>/dev/null
exit $rc
