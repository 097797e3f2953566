#!/usr/bin/env bash
# PPO on Pendulum through the real learner and 2 workers, with a small budget that still tells learning from
# chance (random policy: about -1230). Mid-run the learner is SIGKILLed and resumed from its run directory;
# the workers are never restarted. The resumed run continues at the iteration after its last checkpoint.
source "$(dirname "$0")/lib.sh"
sed -e 's/total_steps: 200000/total_steps: 40000/' -e 's/checkpoint_every: 20/checkpoint_every: 1/' \
  "$SRC/deploy/configs/pendulum-ppo.pbtxt" >"$WORK/ppo.pbtxt"
RUN=$WORK/run
start_learner "$WORK/ppo.pbtxt" "$RUN" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"; W1=$LAST_WORKER
start_worker w2 "$WORK/w2.log"; W2=$LAST_WORKER
wait_for "[[ \$(wc -l <'$RUN/progress.csv' 2>/dev/null || echo 0) -ge 9 ]]" 120 || fail "no 8 updates"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
last=$(ls "$RUN" | grep -o 'ckpt_[0-9]*' | sort | tail -1 | sed 's/ckpt_0*//')
echo "learner killed; last checkpoint iteration $last"
rows_before=$(($(wc -l <"$RUN/progress.csv") - 1))
"$BIN/fishrl-learner" --resume "$RUN" --bind "$EP" >"$WORK/learner2.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
wait_for "! kill -0 $LEARNER 2>/dev/null" 240 || fail "resumed learner did not finish"
wait "$LEARNER" || fail "resumed learner failed"
grep -q "resumed from" "$WORK/learner2.log" || fail "learner did not resume"
# The first row written after the resume continues at the checkpoint's iteration + 1.
col=$(head -1 "$RUN/progress.csv" | tr ',' '\n' | grep -n '^charts/iteration$' | cut -d: -f1)
# A resume drops the rows after its checkpoint and writes them again (docs/service.md, Training rounds):
# progress.csv holds every iteration once, in order, and the resumed learner started at the checkpoint.
iters=$(tail -n +2 "$RUN/progress.csv" | cut -d, -f"$col" | sed 's/\..*//')
[[ "$iters" == "$(seq 1 "$(echo "$iters" | wc -l)")" ]] || fail "progress.csv's iterations are not 1..N once each"
grep -q "resumed from .*: iteration $last," "$WORK/learner2.log" || fail "the resume did not start at iteration $last"
next=$(tail -n +2 "$RUN/progress.csv" | sed -n "$((last + 1))p" | cut -d, -f"$col")
echo "first iteration after resume: $next"
[[ "${next%.*}" == $((last + 1)) ]] || fail "resume did not continue at iteration $((last + 1))"
# The workers carried on without a restart and exited cleanly on the learner's Shutdown.
wait_for "! kill -0 $W1 2>/dev/null && ! kill -0 $W2 2>/dev/null" 30 || fail "workers did not exit"
wait "$W1" || fail "worker w1 failed"
wait "$W2" || fail "worker w2 failed"
grep -qE "reconnecting|saying hello again" "$WORK/w1.log" || fail "w1 never noticed the learner was gone"
rcol=$(head -1 "$RUN/progress.csv" | tr ',' '\n' | grep -n '^charts/mean_return_last20$' | cut -d: -f1)
final=$(tail -1 "$RUN/progress.csv" | cut -d, -f"$rcol")
echo "mean return of the last 20 episodes after 40k steps: $final (random policy: about -1230)"
awk -v r="$final" 'BEGIN { exit !(r > -700) }' || fail "PPO did not learn: $final"
"$BIN/fishrl-replay" "$RUN/capture.fishrec" --verify || fail "capture after SIGKILL does not verify"
echo "1 passed, 0 failed"
