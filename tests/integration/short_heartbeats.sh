#!/usr/bin/env bash
# Short heartbeats and a slow env step: pendulum-test.pbtxt with 200 ms x 3 (600 ms of silence purges a
# worker) and 0.1 s a step, so a chunk of 25 steps takes 2.5 s and only heartbeats keep the worker alive.
# A stock worker (no flags) takes the interval from the learner's heartbeats, is never purged, both episodes
# are accepted and the run ends cleanly. A worker on its own 1000 ms default was purged 11 times here.
source "$(dirname "$0")/lib.sh"
sed -e 's/heartbeat_liveness: 5/heartbeat_liveness: 3/' -e 's/step_cost_s: 0.002/step_cost_s: 0.1/' \
    -e 's/episodes: 20/episodes: 2/' -e 's/max_steps: 200/max_steps: 30/' \
    "$SRC/deploy/configs/pendulum-test.pbtxt" >"$WORK/short.pbtxt"
for want in "heartbeat_interval_ms: 200" "heartbeat_liveness: 3" "chunk_frames: 25" "step_cost_s: 0.1" \
    "episodes: 2" "max_steps: 30" "reconnect_min_ms: 100" "reconnect_max_ms: 1000"; do
  grep -q "$want" "$WORK/short.pbtxt" || fail "pendulum-test.pbtxt changed shape ($want): update this test's edits"
done
start_learner "$WORK/short.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
WORKER=$LAST_WORKER
wait_for "! kill -0 $LEARNER 2>/dev/null" 60 || fail "the run did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc"
grep -q "learner's network settings: heartbeat 200 ms x 3, reconnect back-off 100-1000 ms" "$WORK/w1.log" ||
  fail "the worker did not take the learner's settings"
lost=$(grep -c "lost (" "$WORK/learner.log" || true)
[[ $lost == 0 ]] || fail "the learner purged the healthy worker $lost times"
! grep -q "learner silent" "$WORK/w1.log" || fail "the worker thought the learner was gone"
rows=$(tail -n +2 "$WORK/run/episodes.csv" | wc -l)
[[ $rows == 2 ]] || fail "$rows episodes accepted, expected 2"
grep "learner done" "$WORK/learner.log" | sed 's/.* info //'
wait_for "! kill -0 $WORKER 2>/dev/null" 20 || fail "worker did not exit on the learner's shutdown"
wait "$WORKER" || fail "worker exited with an error"
grep -q "stopping: worker w1 | episodes 2 | idle" "$WORK/w1.log" || fail "no final worker status line"
grep "stopping: " "$WORK/w1.log" | sed 's/.* info //'
echo "1 passed, 0 failed"
