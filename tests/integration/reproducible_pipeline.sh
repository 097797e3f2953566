#!/usr/bin/env bash
# The main job's pipeline is a function of the build, the config and the seed: the 16-cell pipeline (gait
# search, BC, PPO, evaluations, refinement check) with 1 worker, and with 2 whose learner is SIGKILLed during
# PPO and resumed, writes byte-identical progress.csv and summary.csv, and the same PPO checkpoints.
source "$(dirname "$0")/lib.sh"
tiny_quick_config "$WORK/tiny.pbtxt" -e 's/^  total_steps: 2000/  total_steps: 5000/' \
  -e 's/^learner { checkpoint_every: 5/learner { checkpoint_every: 1/'
grep -q "checkpoint_every: 1 " "$WORK/tiny.pbtxt" || fail "quick.pbtxt changed shape: update this test's edit"
export FISHRL_CACHE_DIR="$WORK/cache"

A=$WORK/one
start_learner "$WORK/tiny.pbtxt" "$A" "$WORK/one.log"
start_worker a1 "$WORK/a1.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 400 || fail "the 1-worker pipeline did not finish"
wait "$LEARNER" || fail "the 1-worker pipeline failed"

B=$WORK/two
start_learner "$WORK/tiny.pbtxt" "$B" "$WORK/two.log"
start_worker b1 "$WORK/b1.log"
start_worker b2 "$WORK/b2.log"
wait_for "compgen -G '$B/ckpt_000000002.fishckpt' >/dev/null" 300 || fail "no second PPO checkpoint"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
echo "2-worker pipeline killed during PPO after $(($(wc -l <"$B/progress.csv") - 1)) updates"
"$BIN/fishrl-learner" --resume "$B" --bind "$EP" >"$WORK/two-2.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
wait_for "! kill -0 $LEARNER 2>/dev/null" 400 || fail "the resumed pipeline did not finish"
wait "$LEARNER" || fail "the resumed pipeline failed"
grep -q "resumed from" "$WORK/two-2.log" || fail "PPO did not resume from its checkpoint"

for f in progress.csv summary.csv; do
  cmp -s "$A/$f" "$B/$f" || { diff "$A/$f" "$B/$f" | head -20; fail "$f differs between the runs"; }
  echo "identical: $f ($(wc -l <"$A/$f") lines)"
done
for f in "$A"/ckpt_*.fishckpt "$A/best.fishckpt" "$A/bc/ckpt_000000000.fishckpt"; do
  cmp -s "$f" "$B/${f#"$A"/}" || fail "checkpoint ${f#"$A"/} differs between the runs"
done
[[ $(ls "$A" | grep -c '^ckpt_') == $(ls "$B" | grep -c '^ckpt_') ]] || fail "the runs kept different checkpoints"
echo "identical: $(ls "$A" | grep -c '^ckpt_') PPO checkpoints, best.fishckpt and the BC checkpoint"
grep "^| PPO final" "$A/summary.md" | head -2
echo "1 passed, 0 failed"
