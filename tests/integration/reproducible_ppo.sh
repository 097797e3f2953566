#!/usr/bin/env bash
# A PPO run is a function of the build, the config and the seed: Pendulum PPO through the real learner with
# 1 worker and with 3 writes byte-identical progress.csv, episodes.csv and checkpoints. The same holds for
# the throughput mode (learner.max_policy_lag: 1, rollouts overlapping the update at a fixed lag) with 1
# worker and with 3 whose learner is SIGKILLed mid-run and resumed: progress.csv and the final checkpoint.
source "$(dirname "$0")/lib.sh"
sed -e 's/total_steps: 200000/total_steps: 12000/' -e 's/checkpoint_every: 20/checkpoint_every: 2/' \
  -e 's/keep_checkpoints: 3/keep_checkpoints: 10/' "$SRC/deploy/configs/pendulum-ppo.pbtxt" >"$WORK/sync.pbtxt"
sed -e 's/^learner {/learner { max_policy_lag: 1/' "$WORK/sync.pbtxt" >"$WORK/lag.pbtxt"
grep -q "total_steps: 12000" "$WORK/sync.pbtxt" && grep -q "max_policy_lag: 1 checkpoint_every: 2" "$WORK/lag.pbtxt" \
  || fail "pendulum-ppo.pbtxt changed shape: update this test's edits"

# run CONFIG RUN_DIR WORKERS [KILL_AFTER_ROWS]: one run to its end; with KILL_AFTER_ROWS the learner is
# SIGKILLed once progress.csv has that many rows, then resumed (the workers carry on).
run() {
  local cfg=$1 dir=$2 n=$3 kill_after=${4:-} i
  start_learner "$cfg" "$dir" "$WORK/$(basename "$dir").log"
  for ((i = 1; i <= n; i++)); do start_worker "$(basename "$dir")-w$i" "$WORK/$(basename "$dir")-w$i.log"; done
  if [[ -n $kill_after ]]; then
    wait_for "[[ \$(wc -l <'$dir/progress.csv' 2>/dev/null || echo 0) -gt $kill_after ]]" 120 || fail "no $kill_after updates in $dir"
    kill -9 "$LEARNER"
    wait "$LEARNER" 2>/dev/null || true
    echo "$dir: learner killed after $(($(wc -l <"$dir/progress.csv") - 1)) updates"
    "$BIN/fishrl-learner" --resume "$dir" --bind "$EP" >"$WORK/$(basename "$dir")-2.log" 2>&1 &
    LEARNER=$!
    PIDS+=("$LEARNER")
  fi
  wait_for "! kill -0 $LEARNER 2>/dev/null" 240 || fail "$dir did not finish"
  wait "$LEARNER" || fail "$dir: learner failed"
}
same() {  # same FILE_A FILE_B WHAT
  cmp -s "$1" "$2" || { cmp "$1" "$2" || true; fail "$3 differ: $1 $2"; }
  echo "identical: $3 ($(wc -l <"$1") lines)"
}

run "$WORK/sync.pbtxt" "$WORK/s1" 1
run "$WORK/sync.pbtxt" "$WORK/s3" 3
same "$WORK/s1/progress.csv" "$WORK/s3/progress.csv" "synchronous progress.csv, 1 and 3 workers"
same "$WORK/s1/episodes.csv" "$WORK/s3/episodes.csv" "synchronous episodes.csv, 1 and 3 workers"
n=0
for f in "$WORK"/s1/ckpt_*.fishckpt "$WORK/s1/best.fishckpt"; do
  same "$f" "$WORK/s3/$(basename "$f")" "checkpoint $(basename "$f")"
  n=$((n + 1))
done
((n >= 6)) || fail "expected at least 6 checkpoints, found $n"
# The arrivals (which worker ran what) are the part that differs.
[[ $(tail -n +2 "$WORK/s3/arrivals.csv" | cut -d, -f3 | sort -u | wc -l) -ge 2 ]] || fail "3 workers, yet one ran everything"

run "$WORK/lag.pbtxt" "$WORK/l1" 1
run "$WORK/lag.pbtxt" "$WORK/l3" 3 3
grep -q "resumed from" "$WORK/l3-2.log" || fail "the lagged run did not resume"
same "$WORK/l1/progress.csv" "$WORK/l3/progress.csv" "lag-1 progress.csv, 1 worker and 3 with a SIGKILL"
last=$(ls "$WORK/l1" | grep '^ckpt_' | sort | tail -1)
same "$WORK/l1/$last" "$WORK/l3/$last" "lag-1 final checkpoint $last"
# The lag is real: every update after the first two trains on frames one version old.
col=$(head -1 "$WORK/l1/progress.csv" | tr ',' '\n' | grep -n '^train/version_diff_avg$' | cut -d: -f1)
lags=$(tail -n +4 "$WORK/l1/progress.csv" | cut -d, -f"$col" | sort -u)
[[ $lags == 1 ]] || fail "lag-1 updates should train on frames 1 version old, found: $lags"
# And it is not the synchronous run.
cmp -s "$WORK/s1/progress.csv" "$WORK/l1/progress.csv" && fail "lag 1 and synchronous runs are identical"
echo "1 passed, 0 failed"
