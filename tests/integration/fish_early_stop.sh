#!/usr/bin/env bash
# A fish gait beyond the hard limits stops every episode early with its reason, and the same worker goes on
# to take the next lease: 4 episodes, 1 worker, each ended by "link 3 angle beyond limit", the worker alive.
source "$(dirname "$0")/lib.sh"
cat >"$WORK/fish-limits.pbtxt" <<CFG
name: "fish-early-stop"
seed: 1
network { chunk_frames: 20 heartbeat_interval_ms: 200 }
env {
  fish { resolution: 16 reynolds: 6000 control_dt: 0.01 spin_up_time: 0.5 theta_limit_deg: 20 }
  max_steps: 200
}
job {
  mode: ROLLOUT
  episodes: 4
  gait { amplitude: [0.0, 0.0, 0.03, 0.0] omega: 1.0 phase: [0, 0, 0, 0] }
}
CFG
export FISHRL_CACHE_DIR="$WORK/cache"
start_learner "$WORK/fish-limits.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
WORKER=$LAST_WORKER
wait_for "! kill -0 $LEARNER 2>/dev/null" 120 || fail "rollout did not finish"
wait "$LEARNER" || fail "learner failed"
rows=$(tail -n +2 "$WORK/run/arrivals.csv")
echo "$rows"
[[ $(echo "$rows" | wc -l) -eq 4 ]] || fail "expected 4 episodes"
[[ $(echo "$rows" | grep -c "link 3 angle beyond limit") -eq 4 ]] || fail "every episode must stop early with its reason"
# 20 degrees at 0.03 rad per step (cos(t) ~ 1 early on): the 12th step crosses it.
[[ $(echo "$rows" | cut -d, -f5 | sort -u) == 12 ]] || fail "early stop at the wrong step"
wait_for "! kill -0 $WORKER 2>/dev/null" 20 || fail "worker did not exit on the learner's shutdown"
wait "$WORKER" || fail "worker exited with an error"
echo "1 passed, 0 failed"
