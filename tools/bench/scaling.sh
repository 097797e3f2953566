#!/usr/bin/env bash
# Scaling over cores (issue 12, point 5): episodes per second of one learner with 1..W workers on this machine,
# a fixed trig gait at R cells per L* (200-step episodes), and the learner's CPU per accepted frame. The
# spin-up flow is computed once first (a warm-up episode fills the cache every worker reads), so the rows
# measure episodes only. Every row is its own run of the same job; the ratio is against the 1-worker row of
# the same round. The rounds run 1..W workers in turn, K times, so that a drift of the host's speed over
# minutes (13 % between invocations on the shared VM) falls on both sides of a ratio; the last table gives each
# worker count's median over the rounds, and fishrl-bench machine then prints what the machine allows W threads
# (fork and join, compute and bandwidth speed-ups). Needs the cores to itself: stop other work first.
#   tools/bench/scaling.sh [--bin DIR] [--resolution R] [--episodes-per-worker E] [--workers W] [--rounds K]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=$ROOT/build/bin
RES=48
EPW=6
WMAX=$(nproc)
ROUNDS=3
while (($#)); do
  case "$1" in
    --bin) BIN=$2; shift 2 ;;
    --resolution) RES=$2; shift 2 ;;
    --episodes-per-worker) EPW=$2; shift 2 ;;
    --workers) WMAX=$2; shift 2 ;;
    --rounds) ROUNDS=$2; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "scaling.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "$RES" "$EPW" "$WMAX" "$ROUNDS"; do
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
# The watch loop below runs beside the workers and must not take their CPU. A loop that forks (tail, wc, date,
# awk and sleep, 20 times a second) used 1.79 s of CPU in 9.5 s, 19 % of a core, against 0.08 s for this one
# with bash builtins only. On W workers and W cores there is no idle core to absorb it: 2 workers read 1.83x
# with the forking loop and 1.97-1.99x (medians of 5 rounds) without it.
# cpu_ticks PID VAR: VAR = user + system clock ticks of a live process (-1 once it is gone; a learner just
# started has 0). The stat line's fields after the command name: the name holds no spaces here.
cpu_ticks() {
  local -a st
  if read -r -a st <"/proc/$1/stat" 2>/dev/null; then printf -v "$2" '%d' $((st[13] + st[14])); else printf -v "$2" '%d' -1; fi
}
# read_rows FILE: CSV = the lines of FILE (empty while it does not exist yet), CSV[0] the header; NROWS = the
# rows after it
read_rows() {
  CSV=()
  [[ -f "$1" ]] && mapfile -t CSV <"$1" 2>/dev/null
  NROWS=$((${#CSV[@]} > 0 ? ${#CSV[@]} - 1 : 0))
}
exec {NAP_FD}<> <(:)  # nap S: sleep S seconds without a fork (a read that times out on a pipe nobody writes)
nap() { read -r -t "$1" -u "$NAP_FD" _ || true; }
# run W EPISODES: prints "episodes_per_s learner_cpu_us_per_frame": the rate summed over the workers, each from
# its first finished episode to its last, and the learner's CPU from the first finished episode to the last (the
# learner's start, the workers' connection and the first episodes' start-up excluded)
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
  # Each worker's rate from its own first finished episode to its last, summed over the workers: a window from
  # the first episode any worker finished to the last one would count the other workers' first episodes
  # inside it, a bias of up to +1/(E-1) that depends on how the workers' finishing times interleave.
  local rows=0 last=0 c1=0 cpu1=0 cpu2=0 now c i row rest wk
  local -A wn=() wfirst=() wlast=()
  while kill -0 "$lpid" 2>/dev/null; do
    read_rows "$dir/episodes.csv"
    rows=$NROWS
    now=$EPOCHREALTIME
    cpu_ticks "$lpid" c
    ((c >= 0)) || break  # gone between the two reads: its last rows are not timed
    if ((rows > last)); then
      ((c1 > 0)) || c1=$rows cpu1=$c  # the first finished episodes: the learner's CPU is counted from here
      cpu2=$c
      for ((i = last + 1; i <= rows; ++i)); do  # the worker column: the third
        row=${CSV[i]} rest=${row#*,} rest=${rest#*,} wk=${rest%%,*}
        wn[$wk]=$((${wn[$wk]:-0} + 1)) wlast[$wk]=$now
        [[ -n "${wfirst[$wk]:-}" ]] || wfirst[$wk]=$now
      done
      last=$rows
    fi
    nap 0.05
  done
  wait "$lpid" || { echo "scaling.sh: the learner failed (run of $w workers):" >&2; tail -5 "$WORK/learner.log" >&2; exit 1; }
  kill "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
  read_rows "$dir/episodes.csv"
  rows=$NROWS
  ((rows == n)) || { echo "scaling.sh: the learner ended with $rows of $n episodes" >&2; exit 1; }
  [[ "${3:-}" == warm ]] && return 0
  local spans=""
  for wk in "${!wn[@]}"; do spans+="${wn[$wk]} ${wfirst[$wk]} ${wlast[$wk]} "; done
  ((last - c1 >= 1)) || { echo "scaling.sh: only $((last - c1 + 1)) episodes seen finishing: too few to time" >&2; exit 1; }
  awk -v spans="$spans" -v n=$((last - c1)) -v c1="$cpu1" -v c2="$cpu2" -v hz="$(getconf CLK_TCK)" 'BEGIN {
    k = split(spans, v, " "); rate = 0; used = 0
    for (i = 1; i + 2 <= k; i += 3) if (v[i] >= 2 && v[i + 2] > v[i + 1]) { rate += (v[i] - 1) / (v[i + 2] - v[i + 1]); ++used }
    if (used == 0) { print "scaling.sh: no worker finished two episodes: too few to time" > "/dev/stderr"; exit 1 }
    printf "%.4f %.0f\n", rate, (c2 - c1) / hz / (n * 200) * 1e6 }'
}
echo "[scaling] warm-up: two episodes compute the $RES-cell spin-up flow for the cache" >&2
run 1 2 warm
printf "| round | workers | episodes | episodes/s | speed-up vs 1 worker | learner CPU us per frame |\n"
printf "|---:|---:|---:|---:|---:|---:|\n"
declare -A ratios cpus
for r in $(seq "$ROUNDS"); do
  base=""
  for w in $(seq "$WMAX"); do
    n=$((w * EPW))
    read -r rate cpu < <(run "$w" "$n")
    base=${base:-$rate}
    ratio=$(awk -v r="$rate" -v b="$base" 'BEGIN { printf "%.3f", r / b }')
    ratios[$w]+="$ratio " cpus[$w]+="$cpu "
    printf "| %d | %d | %d | %.3f | %.2f | %s |\n" "$r" "$w" "$n" "$rate" "$ratio" "$cpu"
  done
done
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
printf "\n| workers | median speed-up over %d rounds | speed-ups | median learner CPU us per frame |\n" "$ROUNDS"
printf "|---:|---:|---|---:|\n"
for w in $(seq "$WMAX"); do
  printf "| %d | %.2f | %s| %s |\n" "$w" "$(median <<<"${ratios[$w]}")" "${ratios[$w]}" "$(median <<<"${cpus[$w]}")"
done
echo "(R = $RES cells per L*, 200-step episodes of one trig gait; each worker's rate from its first finished episode to its last, summed over the workers)"
# What the machine allows W processes: two threads share the memory path and the cores as two workers do, so
# the triad's speed-up is the ceiling a bandwidth-bound episode meets here (docs/service.md, points 3 and 5).
if ((WMAX >= 2)) && [[ -x "$BIN/fishrl-bench" ]]; then
  echo
  "$BIN/fishrl-bench" machine --threads "$WMAX"
fi
