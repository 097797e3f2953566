#!/usr/bin/env bash
# BC then PPO in one learner: reference episodes are leased to workers, cloned, and PPO starts from them.
# The reference actions carry N(0, 0.3^2) noise, so the clone's MSE cannot go below ~0.09; it must get near it.
source "$(dirname "$0")/lib.sh"
start_learner "$SRC/deploy/configs/pendulum-pipeline.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
start_worker w2 "$WORK/w2.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 240 || fail "pipeline did not finish"
wait "$LEARNER" || fail "learner failed"
first=$(sed -n 2p "$WORK/run/bc_progress.csv" | cut -d, -f3)
last=$(tail -1 "$WORK/run/bc_progress.csv" | cut -d, -f3)
echo "BC held-out MSE: $first -> $last"
awk -v a="$first" -v b="$last" 'BEGIN { exit !(b < 0.2 && b < a / 5) }' || fail "BC did not fit"
grep -q "PPO starts from" "$WORK/learner.log" || fail "PPO did not start from the BC weights"
[[ $(tail -n +2 "$WORK/run/progress.csv" | wc -l) -ge 15 ]] || fail "PPO did not run its updates"
echo "1 passed, 0 failed"
