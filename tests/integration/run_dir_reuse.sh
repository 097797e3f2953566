#!/usr/bin/env bash
# A run directory belongs to one run. The same command again on a finished run dir is refused (exit 2, one
# line naming --resume) and changes nothing there; --resume of a job that cannot continue (ROLLOUT), the gait
# search and an evaluation are refused on it too. A learner that could not bind leaves no run behind, so its
# run dir works on the next try; PPO resumed before its first checkpoint starts over in place.
source "$(dirname "$0")/lib.sh"
sed -e 's/episodes: 20/episodes: 2/' "$SRC/deploy/configs/pendulum-test.pbtxt" >"$WORK/two.pbtxt"
grep -q "episodes: 2$" "$WORK/two.pbtxt" || fail "pendulum-test.pbtxt changed shape: update this test's edit"
RUN=$WORK/run
holds_run() { [[ -e $1/config.pbtxt || -e $1/episodes.csv || -e $1/capture.fishrec ]]; }

# A PPO learner holds the port; a second learner on it cannot bind and must leave its run dir empty.
start_learner "$SRC/deploy/configs/pendulum-ppo.pbtxt" "$WORK/ppo" "$WORK/ppo.log"
"$BIN/fishrl-learner" --config "$WORK/two.pbtxt" --run-dir "$RUN" --bind "$EP" >"$WORK/nobind.log" 2>&1 &&
  fail "a second learner bound the same endpoint"
grep -q "cannot bind" "$WORK/nobind.log" || fail "the bind failure was not reported"
! holds_run "$RUN" || fail "a learner that could not bind left a run in $RUN"

# PPO killed before its first checkpoint: --resume starts it over in that dir instead of failing.
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
compgen -G "$WORK/ppo/ckpt_*" >/dev/null && fail "test setup: PPO wrote a checkpoint before any episode"
"$BIN/fishrl-learner" --resume "$WORK/ppo" --bind "$EP" >"$WORK/ppo2.log" 2>&1 &
LEARNER=$!
PIDS+=("$LEARNER")
wait_for "grep -q listening '$WORK/ppo2.log' || ! kill -0 $LEARNER 2>/dev/null" 60 || fail "resumed PPO did not start"
grep -q "no PPO checkpoint there yet; PPO starts at its first iteration" "$WORK/ppo2.log" ||
  fail "PPO resumed without a checkpoint did not start over"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true

# The rollout, run to the end in the dir the failed learner left empty.
start_learner "$WORK/two.pbtxt" "$RUN" "$WORK/learner1.log"
start_worker w1 "$WORK/w1.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 60 || fail "the rollout did not finish"
wait "$LEARNER" || fail "the rollout failed"
[[ $(tail -n +2 "$RUN/episodes.csv" | wc -l) == 2 ]] || fail "expected 2 episodes"
sums() { md5sum "$RUN/config.pbtxt" "$RUN/episodes.csv" "$RUN/capture.fishrec"; }
before=$(sums)

# The same command again: refused with one line naming --resume, nothing written.
refused() {  # refused LOG WHAT CMD...: exit code 2 and one error line containing WHAT
  local log=$1 what=$2 rc
  shift 2
  "$@" >"$log" 2>&1 && rc=0 || rc=$?
  [[ $rc == 2 ]] || fail "exit code $rc, expected 2: $*"
  grep -qF -- "$what" "$log" || fail "no '$what' in $log"
  [[ $(grep -c " error " "$log") == 1 ]] || fail "the refusal is not one error line"
  sed 's/.* error //' "$log" | grep -F -- "$what"
}
refused "$WORK/again.log" "run dir $RUN already holds a run (config.pbtxt, episodes.csv, capture.fishrec): continue it with --resume $RUN, or give this run a new --run-dir" \
  "$BIN/fishrl-learner" --config "$WORK/two.pbtxt" --run-dir "$RUN" --bind "$EP"
refused "$WORK/resume.log" "job ROLLOUT cannot continue a run" "$BIN/fishrl-learner" --resume "$RUN" --bind "$EP"
refused "$WORK/gaits.log" "holds a ROLLOUT run, not a gait search" \
  "$BIN/fishrl-gaits" --config "$SRC/deploy/configs/gaits-test.pbtxt" --run-dir "$RUN" --bind "$EP"
refused "$WORK/eval.log" "an evaluation writes a capture and episodes.csv of its own" \
  "$BIN/fishrl-learner" --config "$WORK/two.pbtxt" --eval "$WORK/ppo" --run-dir "$RUN" --bind "$EP"
[[ $(sums) == "$before" ]] || fail "a refused learner changed the run dir"
echo "1 passed, 0 failed"
