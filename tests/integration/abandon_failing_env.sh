#!/usr/bin/env bash
# An env that throws at reset on the worker (env.pendulum.fail_reset) fails every attempt. Each episode is
# abandoned after learner.max_episode_attempts with the worker's reason and what to do, the rollout ends
# instead of reissuing them forever, the learner exits 1, and the worker, alive throughout, exits cleanly on
# the learner's Shutdown. A fish config the environment would refuse (10 cells per length: 60 cells, not a
# multiple of 8) is refused by the learner itself at startup, exit 2, before any lease.
source "$(dirname "$0")/lib.sh"
cat >"$WORK/bad-fish.pbtxt" <<CFG
name: "bad-fish"
env { fish { resolution: 10 pressure_sensors: false } max_steps: 20 }
job { mode: ROLLOUT episodes: 2 gait { amplitude: [0, 0, 0.03, 0] omega: 1.0 phase: [0, 0, 0, 0] } }
CFG
"$BIN/fishrl-learner" --config "$WORK/bad-fish.pbtxt" --run-dir "$WORK/run-fish" --bind "$EP" >"$WORK/fish.log" 2>&1 \
  && rc=0 || rc=$?
[[ $rc == 2 ]] || fail "a fish grid that is not a multiple of 8 gave learner exit $rc, expected 2"
grep -q "env.fish: domain_length x resolution = 60.* multiple of 8" "$WORK/fish.log" || fail "$(cat "$WORK/fish.log")"
cat >"$WORK/bad-env.pbtxt" <<CFG
name: "abandon-failing-env"
network { heartbeat_interval_ms: 200 }
env { pendulum { fail_reset: true } max_steps: 20 }
job { mode: ROLLOUT episodes: 2 fixed_policy { gain: [-1.0] bias: [0.0] noise_std: 0.5 } }
learner { max_episode_attempts: 2 }
CFG
start_learner "$WORK/bad-env.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
WORKER=$LAST_WORKER
wait_for "! kill -0 $LEARNER 2>/dev/null" 60 || fail "the learner is still reissuing the failing episodes"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 1 ]] || fail "learner exit code $rc, expected 1 (a failed job)"
n=$(grep -c "abandoned after 2 failed attempts" "$WORK/learner.log" || true)
[[ $n == 2 ]] || fail "expected 2 abandoned episodes in the log, found $n"
grep "abandoned after" "$WORK/learner.log" | head -1 | sed 's/.*warning\] //'
grep -q "abandoned after 2 failed attempts (rollout episode, seed [0-9]*.*last: worker error: ENV_FAILURE env.pendulum.fail_reset is set.*What to do: " \
  "$WORK/learner.log" || fail "the abandon warning does not name the spec, the worker's reason and what to do"
grep -q "job rollout failed: 2 of 2 episodes abandoned" "$WORK/learner.log" || fail "the job failure was not reported"
leases=$(grep -c "environment failed" "$WORK/w1.log" || true)
[[ $leases == 4 ]] || fail "the worker ran $leases leases, expected 4 (2 episodes x 2 attempts)"
[[ $(tail -n +2 "$WORK/run/episodes.csv" | wc -l) == 0 ]] || fail "an episode was accepted"
wait_for "! kill -0 $WORKER 2>/dev/null" 20 || fail "worker did not exit on the learner's shutdown"
wait "$WORKER" || fail "worker exited with an error"
echo "1 passed, 0 failed"
