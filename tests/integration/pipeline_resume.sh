#!/usr/bin/env bash
# A pipeline SIGKILLed during PPO and resumed with `fishrl-learner --resume RUN`: the finished gait search and
# BC are kept (no gait runs twice, BC is not retrained), PPO continues at the iteration after its last
# checkpoint, and the evaluations and summary are written. The quick config with tiny budgets (16 cells).
source "$(dirname "$0")/lib.sh"
tiny_quick_config "$WORK/tiny.pbtxt" -e 's/^  total_steps: 2000/  total_steps: 6000/' -e 's/^learner { checkpoint_every: 5/learner { checkpoint_every: 1/' \
  -e 's/^  refine_factors: 2$/  refine_factors: 2\n  refine_checkpoints: 3/'
grep -q "checkpoint_every: 1 " "$WORK/tiny.pbtxt" && grep -q "points: 2 }" "$WORK/tiny.pbtxt" \
  && grep -q "refine_checkpoints: 3" "$WORK/tiny.pbtxt" \
  || fail "quick.pbtxt changed shape: update this test's checkpoint edit"
export FISHRL_CACHE_DIR="$WORK/cache"
R=$WORK/run
start_learner "$WORK/tiny.pbtxt" "$R" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
start_worker w2 "$WORK/w2.log"
wait_for "compgen -G '$R/ckpt_000000002.fishckpt' >/dev/null" 240 || fail "no second PPO checkpoint"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
last=$(ls "$R" | grep -o 'ckpt_[0-9]*' | sort | tail -1 | sed 's/ckpt_0*//')
rows_before=$(($(wc -l <"$R/progress.csv") - 1))
echo "learner killed during PPO; last checkpoint iteration $last, $rows_before progress rows"
[[ -f "$R/bc/ckpt_000000000.fishckpt" ]] || fail "BC had not finished before the kill"
bc_mtime=$(stat -c %Y "$R/bc/ckpt_000000000.fishckpt")
"$BIN/fishrl-learner" --resume "$R" --bind "$EP" >"$WORK/learner2.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
wait_for "! kill -0 $LEARNER 2>/dev/null" 300 || fail "resumed pipeline did not finish"
wait "$LEARNER" || fail "resumed learner failed"
grep -q "BC finished before" "$WORK/learner2.log" || fail "the resumed pipeline did not keep its BC"
[[ $(stat -c %Y "$R/bc/ckpt_000000000.fishckpt") == "$bc_mtime" ]] || fail "BC checkpoint rewritten"
grep -q "resumed from" "$WORK/learner2.log" || fail "PPO did not resume from its checkpoint"
[[ $(tail -n +2 "$R/gaits.csv" | wc -l) -eq 6 ]] || fail "gaits.csv should still hold the 2 grid gaits and the optimiser's 4 once each"
col=$(head -1 "$R/progress.csv" | tr ',' '\n' | grep -n '^charts/iteration$' | cut -d: -f1)
# A resume drops the rows after its checkpoint and writes them again (docs/service.md, Training rounds):
# progress.csv holds every iteration once, in order, and the resumed learner started at the checkpoint.
iters=$(tail -n +2 "$R/progress.csv" | cut -d, -f"$col" | sed 's/\..*//')
[[ "$iters" == "$(seq 1 "$(echo "$iters" | wc -l)")" ]] || fail "progress.csv's iterations are not 1..N once each"
grep -q "resumed from .*: iteration $last," "$WORK/learner2.log" || fail "the resume did not start at iteration $last"
next=$(tail -n +2 "$R/progress.csv" | sed -n "$((last + 1))p" | cut -d, -f"$col")
echo "first PPO iteration after the resume: $next"
[[ "${next%.*}" == $((last + 1)) ]] || fail "PPO did not continue at iteration $((last + 1))"
for row in "best trig gait" "BC start" "PPO final"; do
  grep -q "^| $row | -\?[0-9]" "$R/summary.md" || fail "summary.md lacks the row '$row'"
done
# job.refine_checkpoints 3: PPO's next two checkpoints by the training grid's return run at 32 cells too.
for res in 16 32; do
  for k in 2 3; do
    grep -q "^| PPO checkpoint (rank $k) | $res | -\?[0-9]" "$R/summary.md" ||
      fail "summary.md lacks PPO checkpoint (rank $k) at $res cells"
  done
done
# (This tiny run's checkpoints all stop early, so they rank among themselves, as the final is chosen.)
grep -q "^At 32 cells per L\*: \(the PPO final is still the best of PPO's best 3 checkpoints\|of PPO's best 3 checkpoints on the training grid\|every one of PPO's best 3 checkpoints stopped early\)" \
  "$R/summary.md" || fail "summary.md does not say which of the 3 checkpoints leads at 32 cells"
grep "^At 32 cells per L\*: .*checkpoints" "$R/summary.md"
# Not checked here: that both workers exit. A worker in its reconnect backoff when the learner sends Shutdown
# misses it and waits for the next learner, as a daemon should (seen when the checkpoint evaluations kept the
# learner's loop silent for over a second); the cleanup stops it.
echo "1 passed, 0 failed"
