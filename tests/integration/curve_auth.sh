#!/usr/bin/env bash
# Authenticated workers (network.curve): the learner lets in only the worker whose public key it allows. Three
# others run at the same time and are refused, each logged with its address: a worker without keys, one with
# a key the learner does not list, and one holding another learner's public key. Every accepted episode is the
# allowed worker's; the run finishes. A learner whose key file is missing exits 2 naming it.
source "$(dirname "$0")/lib.sh"
K=$WORK/keys
for n in learner good stranger other-learner; do "$BIN/fishrl-keys" gen "$n" --dir "$K" >/dev/null || fail "fishrl-keys gen $n"; done
cp "$K/good.pub" "$K/allowed"
curve="curve { secret_key_file: \"$K/learner.key\" allowed_keys_file: \"$K/allowed\" }"
sed -e "s|^network {|network {\n  $curve|" "$SRC/deploy/configs/pendulum-test.pbtxt" >"$WORK/curve.pbtxt"
grep -q "secret_key_file" "$WORK/curve.pbtxt" || fail "pendulum-test.pbtxt has no network block: update this test"

# A missing key file: exit 2, the file named.
sed -e "s|$K/learner.key|$K/missing.key|" "$WORK/curve.pbtxt" >"$WORK/missing.pbtxt"
"$BIN/fishrl-learner" --config "$WORK/missing.pbtxt" --run-dir "$WORK/run-missing" --bind "$EP" >"$WORK/missing.log" 2>&1 \
  && rc=0 || rc=$?
[[ $rc == 2 ]] || fail "a missing CURVE key file gave exit $rc, expected 2"
grep -q "missing.key" "$WORK/missing.log" || fail "the missing key file is not named: $(tail -2 "$WORK/missing.log")"

start_learner "$WORK/curve.pbtxt" "$WORK/run" "$WORK/learner.log"
grep -q "CURVE on" "$WORK/learner.log" || fail "the learner did not turn CURVE on"
# The refused ones first, so they are there for the whole run.
"$BIN/fishrl-worker" --connect "$EP" --id nokey >"$WORK/nokey.log" 2>&1 & PIDS+=($!)
"$BIN/fishrl-worker" --connect "$EP" --id stranger --server-key "$K/learner.pub" --key "$K/stranger.key" \
  >"$WORK/stranger.log" 2>&1 & PIDS+=($!)
"$BIN/fishrl-worker" --connect "$EP" --id wrongserver --server-key "$K/other-learner.pub" --key "$K/good.key" \
  >"$WORK/wrongserver.log" 2>&1 & PIDS+=($!)
sleep 2
"$BIN/fishrl-worker" --connect "$EP" --id good --server-key "$K/learner.pub" --key "$K/good.key" >"$WORK/good.log" 2>&1 &
PIDS+=($!)
GOOD=$!
wait_for "! kill -0 $LEARNER 2>/dev/null" 90 || fail "the run did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc"
rows=$(tail -n +2 "$WORK/run/arrivals.csv" | wc -l)
others=$(tail -n +2 "$WORK/run/arrivals.csv" | cut -d, -f3 | grep -vcx good || true)
[[ $rows == 20 && $others == 0 ]] || fail "$rows episodes, $others not from the allowed worker"
grep -qF "connection from 127.0.0.1 refused: its CURVE public key $(cut -d' ' -f2 "$K/stranger.pub")" "$WORK/learner.log" \
  || fail "the stranger's refusal is not logged with its address and key"
n=$(grep -c "connection from 127.0.0.1:[0-9]* refused: CURVE handshake failed" "$WORK/learner.log" || true)
((n >= 2)) || fail "the keyless and the wrong-server-key workers' refusals are not logged ($n lines)"
for w in nokey stranger wrongserver; do
  grep -q "never answered" "$WORK/$w.log" || fail "refused worker $w does not say why it hears nothing"
done
! grep -E "worker (nokey|stranger|wrongserver) (re-)?registered" "$WORK/learner.log" || fail "a refused worker registered"
# status.json, as the last write left it, and fishrl-status's table of it: the one worker, all 20 episodes.
python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))
w = {x["id"]: x for x in s["workers"]}
assert set(w) == {"good"}, w
assert w["good"]["episodes"] == 20 and s["episodes_accepted"] == 20 and s["progress"] == 1.0, s' \
  "$WORK/run/status.json" || fail "status.json: $(head -c 600 "$WORK/run/status.json")"
"$BIN/fishrl-status" "$WORK/run" >"$WORK/status.txt" || fail "fishrl-status failed"
grep -qE "^good +[^ ]+ +[0-9]+ +(idle|gone) +20 " "$WORK/status.txt" || fail "fishrl-status: $(cat "$WORK/status.txt")"
grep -E "refused" "$WORK/learner.log" | sed 's/.*warning //' | sort | uniq -c | sed 's/^/  /' | head -4
echo "allowed worker: $rows episodes; 3 refused workers: no frames"
echo "1 passed, 0 failed"
