#!/usr/bin/env bash
# Scaling over cores (issue 12, point 5): episodes per second of one learner with 1..W workers on this machine,
# a fixed trig gait at R cells per L* (200-step episodes), and the learner's CPU per accepted frame. The
# spin-up flow is computed once first (a warm-up episode fills the cache every worker reads), so the rows
# measure episodes only. Every row is its own run of the same job; the ratio is against the 1-worker row of
# the same invocation. Needs the cores to itself: stop other work first.
#   tools/bench/scaling.sh [--bin DIR] [--resolution R] [--episodes-per-worker E] [--workers W]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=$ROOT/build/bin
RES=48
EPW=6
WMAX=$(nproc)
while (($#)); do
  case "$1" in
    --bin) BIN=$2; shift 2 ;;
    --resolution) RES=$2; shift 2 ;;
    --episodes-per-worker) EPW=$2; shift 2 ;;
    --workers) WMAX=$2; shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) echo "scaling.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "$RES" "$EPW" "$WMAX"; do
  [[ "$v" =~ ^[0-9]+$ && "$v" -ge 1 ]] || { echo "scaling.sh: '$v' is not a positive integer" >&2; exit 2; }
done
[[ -x "$BIN/fishrl-learner" && -x "$BIN/fishrl-worker" ]] || { echo "scaling.sh: no fishrl-learner/worker in $BIN" >&2; exit 2; }
WORK=$(mktemp -d /tmp/fishrl-scaling.XXXXXX)
# Every process started is listed, so an error anywhere (inside run's subshells too) leaves none running.
trap 'xargs -r kill 2>/dev/null <"$WORK/pids" || true; rm -rf "$WORK"' EXIT
: >"$WORK/pids"
export FISHRL_CACHE_DIR=$WORK/cache OPENBLAS_NUM_THREADS=1
config() {  # config EPISODES
  cat <<CFG
name: "scaling"
seed: 1
network { chunk_frames: 50 heartbeat_interval_ms: 1000 }
env {
  fish { resolution: $RES reynolds: 6000 control_dt: 0.01 spin_up_time: 1.0 velocity_limit: 10 }
  max_steps: 200
}
job {
  mode: ROLLOUT
  episodes: $1
  gait { amplitude: [0.0152, 0.0274, 0.0241, 0.0177] omega: 15.41 phase: [3.68, 3.09, 5.15, 4.17] }
}
CFG
}
# cpu_ticks PID: user + system clock ticks of a live process (-1 once it is gone; a learner just started has 0)
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat" 2>/dev/null || echo -1; }
# run W EPISODES: prints "episodes_per_s learner_cpu_us_per_frame", both measured from the first finished
# episode to the last (the learner's start, the workers' connection and the first episodes' start-up excluded)
run() {
  local w=$1 n=$2 port=$((20000 + RANDOM % 20000)) dir=$WORK/run-$1-$RANDOM
  config "$n" >"$WORK/c.pbtxt"
  "$BIN/fishrl-learner" --config "$WORK/c.pbtxt" --run-dir "$dir" --bind "tcp://127.0.0.1:$port" \
    >"$WORK/learner.log" 2>&1 &
  local lpid=$!
  echo "$lpid" >>"$WORK/pids"
  local pids=()
  for k in $(seq "$w"); do
    "$BIN/fishrl-worker" --connect "tcp://127.0.0.1:$port" --id "s$k" >"$WORK/w$k.log" 2>&1 &
    pids+=($!)
    echo "$!" >>"$WORK/pids"
  done
  local rows=0 last=0 t1="" c1=0 cpu1=0 t2=0 cpu2=0 now c
  while kill -0 "$lpid" 2>/dev/null; do
    rows=$( (tail -n +2 "$dir/episodes.csv" 2>/dev/null || true) | wc -l)
    now=$(date +%s.%N)
    c=$(cpu_ticks "$lpid")
    ((c >= 0)) || break  # gone between the two reads: its last rows are not timed
    if ((rows > last)); then
      [[ -z "$t1" ]] && t1=$now c1=$rows cpu1=$c
      t2=$now cpu2=$c last=$rows
    fi
    sleep 0.05
  done
  wait "$lpid" || { echo "scaling.sh: the learner failed (run of $w workers):" >&2; tail -5 "$WORK/learner.log" >&2; exit 1; }
  kill "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
  rows=$(($(tail -n +2 "$dir/episodes.csv" | wc -l)))
  ((rows == n)) || { echo "scaling.sh: the learner ended with $rows of $n episodes" >&2; exit 1; }
  [[ "${3:-}" == warm ]] && return 0
  ((last - c1 >= 1)) || { echo "scaling.sh: only $((last - c1 + 1)) episodes seen finishing: too few to time" >&2; exit 1; }
  awk -v n=$((last - c1)) -v t1="$t1" -v t2="$t2" -v c1="$cpu1" -v c2="$cpu2" -v hz="$(getconf CLK_TCK)" \
    'BEGIN { printf "%.4f %.0f\n", n / (t2 - t1), (c2 - c1) / hz / (n * 200) * 1e6 }'
}
echo "[scaling] warm-up: two episodes compute the $RES-cell spin-up flow for the cache" >&2
run 1 2 warm
printf "| workers | episodes | episodes/s | speed-up vs 1 worker | learner CPU us per frame |\n"
printf "|---:|---:|---:|---:|---:|\n"
base=""
for w in $(seq "$WMAX"); do
  n=$((w * EPW))
  read -r rate cpu < <(run "$w" "$n")
  base=${base:-$rate}
  printf "| %d | %d | %.3f | %.2f | %s |\n" "$w" "$n" "$rate" "$(awk -v r="$rate" -v b="$base" 'BEGIN { print r / b }')" "$cpu"
done
echo "(R = $RES cells per L*, 200-step episodes of one trig gait; rates from the first finished episode to the last)"
