#!/usr/bin/env bash
# Soak: pendulum PPO through the real learner and 2 workers for DURATION seconds (default 1800); a random
# worker is SIGKILLed and restarted every ~30 s (uniform 20-40 s; 8-16 s with --short), and the learner is
# SIGKILLed and resumed twice (at 1/3 and 2/3 of the time). Checks at the end:
#   * the learner's RSS, sampled every 2 s, stays within 10 % of its level after warm-up in each of its
#     three lives (warm-up: the first quarter of each, at least 10 s);
#   * every episode in arrivals.csv is accounted for: distinct (episode, attempt) rows, each with exactly its
#     steps' frames in the capture, and no frames in the capture of an episode that was never accepted other
#     than the one a SIGKILL cut off;
#   * the capture verifies (a torn tail from a SIGKILL is reported, not an error);
#   * the learning curve continues: after each resume the first iteration is the last checkpoint's + 1.
#   tests/soak/soak.sh BIN_DIR SRC_DIR [DURATION_S] [--short]
source "$(dirname "$0")/../integration/lib.sh"
DURATION=${3:-1800}
KILL_MIN=20 KILL_SPAN=20
[[ "${4:-}" == --short ]] && KILL_MIN=8 KILL_SPAN=8
sed -e 's/total_steps: 200000/total_steps: 100000000/' -e 's/checkpoint_every: 20/checkpoint_every: 2/' \
  "$SRC/deploy/configs/pendulum-ppo.pbtxt" >"$WORK/soak.pbtxt"
grep -q "total_steps: 100000000" "$WORK/soak.pbtxt" || fail "pendulum-ppo.pbtxt changed shape: update the soak"
RUN=$WORK/run
life=1
start_learner "$WORK/soak.pbtxt" "$RUN" "$WORK/learner-$life.log"
declare -A W
for w in 1 2; do start_worker "soak-w$w" "$WORK/w$w.log"; W[$w]=$LAST_WORKER; done
t0=$(date +%s)
next_kill=$((t0 + KILL_MIN + RANDOM % KILL_SPAN))
restarts=(0 0) learner_kills=0 worker_kills=0
: >"$WORK/rss.txt"
resume_checks=()
while (($(date +%s) - t0 < DURATION)); do
  now=$(date +%s)
  el=$((now - t0))
  rss=$(awk '/^VmRSS/ { print $2 }' /proc/$LEARNER/status 2>/dev/null || echo 0)
  echo "$life $el $rss" >>"$WORK/rss.txt"
  if ((learner_kills < 2 && el >= (learner_kills + 1) * DURATION / 3)); then
    kill -9 "$LEARNER"; wait "$LEARNER" 2>/dev/null || true
    # The last checkpoint once the learner is dead: read before the kill, a checkpoint written in between (the
    # learner writes one every few iterations; the pipeline of ls, grep and sort forks for a while on a loaded
    # machine) made the resume go on 2 iterations later than this script expected. A checkpoint cut off by the
    # kill is a dot-file (.ckpt_N.fishckpt.tmp), which ls does not list and the resume ignores.
    last=$(ls "$RUN" | grep -o 'ckpt_[0-9]*' | sort | tail -1 | sed 's/ckpt_0*//')
    learner_kills=$((learner_kills + 1))
    rows_before=$(($(wc -l <"$RUN/progress.csv") - 1))
    life=$((life + 1))
    "$BIN/fishrl-learner" --resume "$RUN" --bind "$EP" >"$WORK/learner-$life.log" 2>&1 &
    LEARNER=$!
    PIDS+=("$LEARNER")
    resume_checks+=("$rows_before:$last")
    echo "t=${el}s: learner SIGKILLed (last checkpoint iteration $last) and resumed"
  fi
  if ((now >= next_kill)); then
    w=$((RANDOM % 2 + 1))
    kill -9 "${W[$w]}" 2>/dev/null; wait "${W[$w]}" 2>/dev/null || true
    start_worker "soak-w$w" "$WORK/w$w.log"; W[$w]=$LAST_WORKER
    worker_kills=$((worker_kills + 1))
    next_kill=$((now + KILL_MIN + RANDOM % KILL_SPAN))
  fi
  kill -0 "$LEARNER" 2>/dev/null || fail "the learner died on its own (life $life)"
  sleep 2
done
kill -TERM "$LEARNER"; wait "$LEARNER" || fail "the learner failed on SIGTERM"
for w in 1 2; do kill -TERM "${W[$w]}" 2>/dev/null || true; done
echo "soak: $DURATION s, $worker_kills worker kills, $learner_kills learner kills"

# RSS: flat within 10 % after warm-up in each life.
for l in 1 2 3; do
  awk -v l="$l" '$1 == l' "$WORK/rss.txt" >"$WORK/rss-$l.txt"
  n=$(wc -l <"$WORK/rss-$l.txt")
  ((n >= 10)) || fail "learner life $l: only $n RSS samples"
  read -r warm top <<<"$(awk -v n="$n" '
    { t[NR] = $2; r[NR] = $3 }
    END { w = int(n / 4); if (t[w] - t[1] < 10) for (w = 1; w < n && t[w] - t[1] < 10; w++); 
          base = r[w]; top = 0; for (i = w; i <= n; i++) if (r[i] > top) top = r[i]; print base, top }' "$WORK/rss-$l.txt")"
  echo "learner life $l: RSS after warm-up $((warm / 1024)) MiB, highest later $((top / 1024)) MiB"
  awk -v b="$warm" -v t="$top" 'BEGIN { exit !(t <= 1.10 * b) }' || fail "learner life $l: RSS grew by more than 10 %"
done

# Every episode accounted for.
"$BIN/fishrl-replay" --verify "$RUN/capture.fishrec" >"$WORK/verify.log" 2>&1 || fail "capture does not verify: $(tail -3 "$WORK/verify.log")"
"$BIN/fishrl-replay" --csv "$WORK/frames.csv" "$RUN/capture.fishrec" >/dev/null 2>&1 || fail "capture export failed"
tail -n +2 "$WORK/frames.csv" | cut -d, -f1,2 | sort | uniq -c | awk '{ print $2 "," $1 }' | sort >"$WORK/frames-per-attempt.txt"
tail -n +2 "$RUN/arrivals.csv" | awk -F, '{ print $1 "," $2 "," $5 }' | sort >"$WORK/accepted.txt"
accepted=$(wc -l <"$WORK/accepted.txt")
dups=$(cut -d, -f1,2 "$WORK/accepted.txt" | uniq -d | wc -l)
((dups == 0)) || fail "$dups episodes accepted twice"
join -t, -j1 <(awk -F, '{ print $1 ":" $2 "," $3 }' "$WORK/accepted.txt" | sort) \
  <(awk -F, '{ print $1 ":" $2 "," $3 }' "$WORK/frames-per-attempt.txt" | sort) >"$WORK/joined.txt"
missing=$((accepted - $(awk -F, '$2 == $3' "$WORK/joined.txt" | wc -l)))
((missing == 0)) || fail "$missing accepted episodes without exactly their steps' frames in the capture"
unaccepted=$(join -t, -v2 -j1 <(awk -F, '{ print $1 ":" $2 }' "$WORK/accepted.txt" | sort) \
  <(awk -F, '{ print $1 ":" $2 }' "$WORK/frames-per-attempt.txt" | sort) | wc -l)
((unaccepted <= learner_kills)) || fail "$unaccepted episodes in the capture were never accepted (at most one per SIGKILL)"
echo "episodes: $accepted accepted, each with its frames in the capture; $unaccepted cut off by a SIGKILL"

# The learning curve continues across the resumes: a resume drops the rows after its checkpoint and writes
# them again (docs/service.md, Training rounds), so progress.csv holds every iteration once, in order.
col=$(head -1 "$RUN/progress.csv" | tr ',' '\n' | grep -n '^charts/iteration$' | cut -d: -f1)
iters=$(tail -n +2 "$RUN/progress.csv" | cut -d, -f"$col" | sed 's/\..*//')
[[ "$iters" == "$(seq 1 "$(echo "$iters" | wc -l)")" ]] ||
  fail "progress.csv's iterations are not 1..N once each: $(echo "$iters" | uniq -d | head -3 | tr '\n' ' ')"
for rc in "${resume_checks[@]}"; do
  last=${rc##*:}
  grep -q "resumed from .*: iteration $last," "$WORK"/learner-*.log ||
    fail "no learner resumed from its checkpoint at iteration $last"
done
rcol=$(head -1 "$RUN/progress.csv" | tr ',' '\n' | grep -n '^charts/mean_return_last20$' | cut -d: -f1)
echo "learning curve: $(($(wc -l <"$RUN/progress.csv") - 1)) updates, mean return first $(sed -n 2p "$RUN/progress.csv" | cut -d, -f"$rcol"), last $(tail -1 "$RUN/progress.csv" | cut -d, -f"$rcol")"
echo "1 passed, 0 failed"
