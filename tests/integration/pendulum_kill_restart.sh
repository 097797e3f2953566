#!/usr/bin/env bash
# A learner and 2 workers run 20 pendulum episodes; one worker is SIGKILLed mid-episode and restarted.
# Every episode ends exactly once, none mixes attempts, the capture verifies, a replay gives the same returns.
source "$(dirname "$0")/lib.sh"
CFG=$SRC/deploy/configs/pendulum-test.pbtxt
start_learner "$CFG" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"; W1=$LAST_WORKER
start_worker w2 "$WORK/w2.log"
# Kill w1 while it is inside an episode: wait until it has finished 2 and started a third.
wait_for "[[ \$(grep -c ',w1,' '$WORK/run/arrivals.csv' 2>/dev/null) -ge 2 ]]" 60 || fail "w1 never finished 2 episodes"
sleep 0.15
kill -9 "$W1"
echo "killed w1 (pid $W1)"
sleep 0.3
start_worker w1 "$WORK/w1b.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 120 || fail "learner did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc"

rows=$(tail -n +2 "$WORK/run/arrivals.csv" | wc -l)
uniq=$(tail -n +2 "$WORK/run/arrivals.csv" | cut -d, -f1 | sort -u | wc -l)
echo "accepted episodes: $rows rows, $uniq distinct"
[[ $rows == 20 && $uniq == 20 ]] || fail "expected 20 distinct accepted episodes"
grep -q "lost .*reissued" "$WORK/learner.log" || fail "the killed worker's episode was not reissued"
grep "lost .*reissued" "$WORK/learner.log" | head -2

"$BIN/fishrl-replay" "$WORK/run/capture.fishrec" --verify >"$WORK/verify.txt" || fail "capture does not verify"
cat "$WORK/verify.txt"
# No accepted episode has frames from two attempts, and each has its 200 steps exactly once.
"$BIN/fishrl-replay" "$WORK/run/capture.fishrec" --csv "$WORK/frames.csv"
mixed=$(tail -n +2 "$WORK/frames.csv" | awk -F, '{a[$1","$2]=1} END {for (k in a) {split(k,p,","); n[p[1]]++} for (e in n) if (n[e] > 1) c++; print c+0}')
[[ $mixed == 0 ]] || fail "$mixed episodes mix attempts"
dups=$(tail -n +2 "$WORK/frames.csv" | cut -d, -f1,4 | sort | uniq -d | wc -l)
[[ $dups == 0 ]] || fail "$dups duplicated (episode, step) frames"
nframes=$(tail -n +2 "$WORK/frames.csv" | wc -l)
[[ $nframes == 4000 ]] || fail "expected 4000 frames, got $nframes"

# Replay into a fresh learner as 2 workers: the same per-episode returns (recomputed from frames).
start_learner "$CFG" "$WORK/replayed" "$WORK/learner2.log"
"$BIN/fishrl-replay" "$WORK/run/capture.fishrec" --to "$EP" --workers 2 >"$WORK/replay.log" 2>&1 || fail "replay failed"
wait "$LEARNER" || fail "replay learner failed"
cut -d, -f6 "$WORK/run/arrivals.csv" | tail -n +2 | sort >"$WORK/a.txt"
cut -d, -f6 "$WORK/replayed/arrivals.csv" | tail -n +2 | sort >"$WORK/b.txt"
diff "$WORK/a.txt" "$WORK/b.txt" >/dev/null || fail "replayed returns differ"
echo "replayed returns match ($(wc -l <"$WORK/b.txt") episodes)"
echo "1 passed, 0 failed"
