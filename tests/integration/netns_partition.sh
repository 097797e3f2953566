#!/usr/bin/env bash
# Three hosts on one machine: the learner and two workers each in a network namespace of their own, joined by
# veth pairs through a bridge in a fourth (10.231.x.0/24, addresses of these namespaces only). Links get
# 50 +- 10 ms of delay and 2 % loss (tc netem; where the kernel has no netem, the loss by nftables and the
# delay by tests/integration/lag_relay in front of the learner). Mid-run worker 1's namespace is cut off
# for 20 s, then healed (the worker drops its half-sent attempt when it reconnects, so none of it arrives).
# Then worker 1's link stalls one way: lag_relay holds what it sends for 5 s (longer than the learner's
# heartbeat liveness, shorter than the worker's, since the learner's heartbeats still reach it), so the learner
# purges it and reissues its lease, and then receives the old attempt's chunks late on the same connection.
# Checks: every episode accepted exactly once, each from one attempt; the cut-off worker was purged twice and
# its leases reissued to the other; the late chunks of the stalled attempt arrived and were dropped, none
# accepted; the capture verifies; the learner finished, and the worker came back after the heal. All
# namespaces are deleted at the end. Needs root.
source "$(dirname "$0")/lib.sh"
RELAY_BIN=$3
[[ $(id -u) == 0 ]] || fail "network namespaces need root"
command -v ip >/dev/null && command -v nft >/dev/null || fail "needs ip (iproute2) and nft (nftables)"
tag=$$
NS_H=fishrl-h-$tag NS_L=fishrl-l-$tag NS_1=fishrl-w1-$tag NS_2=fishrl-w2-$tag
NET=10.231.$((tag % 200 + 20))
teardown() {
  for n in $NS_L $NS_1 $NS_2 $NS_H; do
    for p in $(ip netns pids "$n" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
    ip netns del "$n" 2>/dev/null || true
  done
}
trap 'teardown; cleanup' EXIT
in_ns() { local n=$1; shift; ip netns exec "$n" "$@"; }

ip netns add "$NS_H"
in_ns "$NS_H" ip link add br0 type bridge
in_ns "$NS_H" ip link set br0 up
i=0
for n in $NS_L $NS_1 $NS_2; do
  i=$((i + 1))
  ip netns add "$n"
  in_ns "$n" ip link set lo up
  ip link add "fv$tag$i" type veth peer name "fh$tag$i"
  ip link set "fv$tag$i" netns "$n" name eth0
  ip link set "fh$tag$i" netns "$NS_H"
  in_ns "$NS_H" ip link set "fh$tag$i" master br0 up
  in_ns "$n" ip addr add "$NET.$i/24" dev eth0
  in_ns "$n" ip link set eth0 up
done

# Delay and loss on both workers' links. lag_relay always sits in front of the learner (it holds worker 1's
# bytes for the stall below); it also delays when the kernel has no netem.
[[ -x "$RELAY_BIN" ]] || fail "no lag_relay at '$RELAY_BIN'"
LPORT=$PORT
if in_ns "$NS_1" tc qdisc add dev eth0 root netem delay 50ms 10ms loss 2% 2>/dev/null; then
  in_ns "$NS_2" tc qdisc add dev eth0 root netem delay 50ms 10ms loss 2%
  for h in 2 3; do in_ns "$NS_H" tc qdisc add dev "fh$tag$h" root netem delay 50ms 10ms loss 2%; done
  echo "links: tc netem, 50 +- 10 ms each way, 2 % loss"
  RELAY_DELAY=(0 0)
else
  for n in $NS_1 $NS_2; do
    in_ns "$n" nft -f - <<NFT || fail "nftables loss rules refused"
table inet fishrl_loss {
  chain out { type filter hook output priority 0; oifname "eth0" numgen random mod 100 < 2 drop; }
  chain in { type filter hook input priority 0; iifname "eth0" numgen random mod 100 < 2 drop; }
}
NFT
  done
  RELAY_DELAY=(50 10)
  echo "links: no netem in this kernel: 2 % loss by nftables, 50 +- 10 ms by lag_relay (each way)"
fi
ip netns exec "$NS_L" "$RELAY_BIN" "$NET.1:$LPORT" "127.0.0.1:$((LPORT + 1))" "${RELAY_DELAY[@]}" "$tag" "$NET.2" \
  >"$WORK/relay.log" 2>&1 &
RELAY=$!  # ip netns exec execs the relay: this is its pid, for the SIGUSR1 below
PIDS+=($RELAY)
LEARNER_EP="tcp://127.0.0.1:$((LPORT + 1))"

# 40 pendulum episodes of ~2 s (10 ms a step); heartbeats 500 ms x 6 so loss alone never purges anyone.
N_EP=40
sed -e 's/step_cost_s: 0.002/step_cost_s: 0.01/' -e "s/episodes: 20/episodes: $N_EP/" \
    -e 's/heartbeat_interval_ms: 200/heartbeat_interval_ms: 500/' -e 's/heartbeat_liveness: 5/heartbeat_liveness: 6/' \
    "$SRC/deploy/configs/pendulum-test.pbtxt" >"$WORK/run.pbtxt"
grep -q "episodes: $N_EP" "$WORK/run.pbtxt" && grep -q "heartbeat_liveness: 6" "$WORK/run.pbtxt" \
  || fail "pendulum-test.pbtxt changed shape: update this test"
in_ns "$NS_L" "$BIN/fishrl-learner" --config "$WORK/run.pbtxt" --run-dir "$WORK/run" --bind "$LEARNER_EP" \
  >"$WORK/learner.log" 2>&1 &
LEARNER=$!
PIDS+=($LEARNER)
wait_for "grep -q listening '$WORK/learner.log'" 30 || fail "learner did not start"
in_ns "$NS_1" "$BIN/fishrl-worker" --connect "tcp://$NET.1:$LPORT" --id w1 >"$WORK/w1.log" 2>&1 &
PIDS+=($!)
in_ns "$NS_2" "$BIN/fishrl-worker" --connect "tcp://$NET.1:$LPORT" --id w2 >"$WORK/w2.log" 2>&1 &
PIDS+=($!)

# Cut worker 1 off once it is in an episode, for 20 s.
wait_for "[[ \$(tail -n +2 '$WORK/run/arrivals.csv' 2>/dev/null | grep -c ',w1,') -ge 2 ]]" 60 \
  || fail "worker 1 finished no 2 episodes before the partition"
in_ns "$NS_1" nft -f - <<NFT
table inet fishrl_partition {
  chain out { type filter hook output priority -10; oifname "eth0" drop; }
  chain in { type filter hook input priority -10; iifname "eth0" drop; }
}
NFT
t_cut=$(date +%s)
echo "partition: worker 1 cut off after $(tail -n +2 "$WORK/run/arrivals.csv" | wc -l) episodes"
sleep 20
in_ns "$NS_1" nft delete table inet fishrl_partition
echo "healed after $(($(date +%s) - t_cut)) s"
w1_rows=$(tail -n +2 "$WORK/run/arrivals.csv" | grep -c ',w1,' || true)

# Once worker 1 serves again, stall what it sends for 5 s (liveness 6 x 500 ms = 3 s on the learner's side).
wait_for "[[ \$(tail -n +2 '$WORK/run/arrivals.csv' | grep -c ',w1,') -gt $w1_rows ]]" 90 \
  || fail "worker 1 finished no episode after the heal"
sleep 0.5  # into its next episode
lost_before=$(grep -c "worker w1 lost" "$WORK/learner.log" || true)
kill -USR1 "$RELAY"
sleep 5
kill -USR1 "$RELAY"
echo "stall: worker 1's sends held for 5 s, then released"

wait_for "! kill -0 $LEARNER 2>/dev/null" 180 || fail "the learner did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc"
done_line=$(grep "learner done" "$WORK/learner.log" | sed 's/.* info //')
echo "$done_line"

# Every episode once, one attempt each, in arrivals.csv and in the capture.
rows=$(tail -n +2 "$WORK/run/arrivals.csv" | wc -l)
ids=$(tail -n +2 "$WORK/run/arrivals.csv" | cut -d, -f1 | sort -u | wc -l)
[[ $rows == $N_EP && $ids == $N_EP ]] || fail "arrivals.csv: $rows rows, $ids distinct episodes (expected $N_EP and $N_EP)"
"$BIN/fishrl-replay" --verify "$WORK/run/capture.fishrec" >"$WORK/verify.log" 2>&1 || fail "capture does not verify"
"$BIN/fishrl-replay" --csv "$WORK/frames.csv" "$WORK/run/capture.fishrec" >/dev/null 2>&1 || fail "capture export"
mixed=$(tail -n +2 "$WORK/frames.csv" | cut -d, -f1,2 | sort -u | cut -d, -f1 | uniq -d | wc -l)
[[ $mixed == 0 ]] || fail "$mixed episodes in the capture mix frames of two attempts"
frames=$(($(wc -l <"$WORK/frames.csv") - 1))
[[ $frames == $((N_EP * 200)) ]] || fail "capture holds $frames frames, expected $((N_EP * 200)) (each episode's once)"
# Worker 1 was purged during the partition and its episode went to worker 2 as a new attempt.
grep -q "worker w1 lost" "$WORK/learner.log" || fail "the partitioned worker was never purged"
grep -q "reissued" "$WORK/learner.log" || fail "no lease was reissued"
re=$(tail -n +2 "$WORK/run/arrivals.csv" | awk -F, '$2 > 1' | wc -l)
((re >= 1)) || fail "no episode was accepted from a second attempt"
echo "reissued episodes accepted from a later attempt: $re; $(grep -c . "$WORK/verify.log") verify lines, capture OK"
# The stall: worker 1 purged again, and the held chunks of its old attempt reached the learner and were dropped.
lost_after=$(grep -c "worker w1 lost" "$WORK/learner.log" || true)
((lost_after > lost_before)) || fail "the stalled worker was not purged during the stall"
grep -q "holding $NET.2" "$WORK/relay.log" && grep -q "released $NET.2" "$WORK/relay.log" \
  || fail "lag_relay did not hold worker 1 (relay.log: $(tr '\n' ' ' <"$WORK/relay.log"))"
late=$(grep -E "fault 'chunk (from unregistered peer|stale attempt|unknown lease|lease held by another worker)' from peer w1" \
  "$WORK/learner.log" | head -3 || true)
[[ -n "$late" ]] || fail "no late chunk of the stalled attempt reached the learner"
dropped=$(sed -n 's/.* \([0-9]*\) chunks dropped.*/\1/p' <<<"$done_line")
((dropped >= 1)) || fail "the learner's done line counts no dropped chunk: $done_line"
echo "late chunks of the stalled attempt dropped: $dropped; first: $(head -1 <<<"$late" | sed 's/.*fault/fault/')"
# Worker 1 came back after the heal and served again (or the job had ended by then).
grep -E "registered|re-registered" "$WORK/learner.log" | grep -q "w1" || fail "worker 1 never registered"
echo "1 passed, 0 failed"
