#!/usr/bin/env bash
# The learner's network.max_message_bytes reaches a stock worker: it reopens its socket with that limit before
# asking for work, and an episode whose chunk would exceed it fails with an Error naming the limit and what to
# change, instead of a connection the learner's libzmq drops (which would look like a lost worker). Pendulum
# chunks of 200 frames are ~10 KB against a 4096-byte limit: every attempt fails, the episode is abandoned.
source "$(dirname "$0")/lib.sh"
cat >"$WORK/small.pbtxt" <<CFG
name: "message-size"
network { heartbeat_interval_ms: 200 max_message_bytes: 4096 chunk_frames: 200 }
env { pendulum {} max_steps: 200 }
job { mode: ROLLOUT episodes: 1 fixed_policy { gain: [-1.0] bias: [0.0] noise_std: 0.5 } }
learner { max_episode_attempts: 2 }
CFG
start_learner "$WORK/small.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
WORKER=$LAST_WORKER
wait_for "! kill -0 $LEARNER 2>/dev/null" 60 || fail "the learner is still reissuing the episode"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 1 ]] || fail "learner exit code $rc, expected 1 (the episode abandoned)"
grep -q "messages up to 4096 bytes" "$WORK/w1.log" || fail "the worker did not take the learner's limit"
grep -q "reconnecting to take the learner's network.max_message_bytes" "$WORK/w1.log" ||
  fail "the worker did not reopen its socket for the limit"
grep -q "abandoned after 2 failed attempts.*MESSAGE_TOO_LARGE a FrameChunk of [0-9]* bytes exceeds network.max_message_bytes 4096: raise it, or lower network.chunk_frames" \
  "$WORK/learner.log" || fail "the abandon warning does not name the message size and what to change"
grep -q "lost (" "$WORK/learner.log" && fail "the worker was lost: its connection was dropped"
grep "abandoned after" "$WORK/learner.log" | head -1 | sed 's/.* warning //' | cut -c1-240
wait_for "! kill -0 $WORKER 2>/dev/null" 20 || fail "worker did not exit on the learner's shutdown"
wait "$WORKER" || fail "worker exited with an error"
grep "stopping: " "$WORK/w1.log" | sed 's/.* info //'
echo "1 passed, 0 failed"
