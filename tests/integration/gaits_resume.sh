#!/usr/bin/env bash
# The gait search (fishrl-gaits, deploy/configs/gaits-test.pbtxt, 12 gaits) through 2 workers. The learner is
# SIGKILLed midway and gaits.csv left with a torn last line, as a crash while writing a row would leave it; the
# restarted search on the same run dir completes without redoing a finished gait: every gait exactly once,
# pareto.csv written, the capture verifies. Then a changed search is refused on that run dir, and BC trains on
# the captured episodes of its best gaits (job.bc_gait_run), or runs them again where the capture is missing or
# of another env. Last, the search ranked for another reward preference (fishrl-gaits --beta; BC at another beta)
# from its capture without running a gait again, the re-scored return equal to a run in that preference. Last,
# the optimiser stage (job.gait_search.optimiser: 4 Sobol gaits, then CMA-ES in 2 generations of 4) killed in the
# optimiser and resumed: every gait once, the optimiser continuing in its generation, the same gaits as a search
# that was not killed.
source "$(dirname "$0")/lib.sh"
CFG=$SRC/deploy/configs/gaits-test.pbtxt
RUN=$WORK/run
TOTAL=12
rows() { if [[ -f $RUN/gaits.csv ]]; then echo $(($(wc -l <"$RUN/gaits.csv") - 1)); else echo 0; fi; }

LEARNER_BIN=fishrl-gaits
start_learner "$CFG" "$RUN" "$WORK/gaits1.log"
start_worker w1 "$WORK/w1.log"; W1=$LAST_WORKER
start_worker w2 "$WORK/w2.log"; W2=$LAST_WORKER
wait_for "[[ \$(rows) -ge 3 ]]" 90 || fail "3 gaits did not finish"
# Freeze the workers so nothing arrives while the learner dies, then kill it without warning.
kill -STOP "$W1" "$W2"
sleep 0.5
before=$(rows)
((before < TOTAL)) || fail "the search finished before the kill"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
echo "killed the learner with $before of $TOTAL gaits in gaits.csv"
cp "$RUN/gaits.csv" "$WORK/gaits_before.csv"
printf '5,0,0.02,0.0' >>"$RUN/gaits.csv"  # half a row

start_learner "$CFG" "$RUN" "$WORK/gaits2.log"
grep -q "last line was cut off" "$WORK/gaits2.log" || fail "the torn line was not reported"
grep -q "$TOTAL distinct gaits (GRID), $before done in" "$WORK/gaits2.log" || fail "the search did not resume from gaits.csv"
kill -CONT "$W1" "$W2"  # they find the restarted learner by themselves
wait_for "! kill -0 $LEARNER 2>/dev/null" 90 || fail "the resumed search did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc"

[[ $(rows) == "$TOTAL" ]] || fail "gaits.csv has $(rows) rows, expected $TOTAL"
distinct=$(tail -n +2 "$RUN/gaits.csv" | cut -d, -f1 | sort -u | wc -l)
[[ $distinct == "$TOTAL" ]] || fail "gaits.csv has $distinct distinct gaits, expected $TOTAL"
head -n $((before + 1)) "$RUN/gaits.csv" | cmp -s - "$WORK/gaits_before.csv" || fail "rows written before the kill changed"
accepted=$(grep -c ',gait,' "$RUN/episodes.csv")
[[ $accepted == "$TOTAL" ]] || fail "$accepted gait episodes accepted over both runs, expected $TOTAL: a gait ran twice"
front=$(($(wc -l <"$RUN/pareto.csv") - 1))
((front >= 1)) || fail "pareto.csv is empty"
"$BIN/fishrl-replay" "$RUN/capture.fishrec" --verify >"$WORK/verify.txt" || fail "capture does not verify"
grep "gait search done" "$WORK/gaits2.log" | sed 's/.*info //'
echo "gaits.csv: $TOTAL gaits once each ($before before the kill); pareto.csv: $front gaits"

# The same run dir with another grid: refused, with the row and what to do.
sed 's/omega { min: 6.2832 max: 18.8496 points: 3 }/omega { min: 6.2832 max: 12.5664 points: 3 }/' "$CFG" >"$WORK/other.pbtxt"
cmp -s "$CFG" "$WORK/other.pbtxt" && fail "test setup: the changed config is the same"
"$BIN/fishrl-gaits" --config "$WORK/other.pbtxt" --run-dir "$RUN" --bind "$EP" >"$WORK/other.log" 2>&1 &&
  fail "a changed gait_search was accepted on the old run dir"
grep -q "another job.gait_search" "$WORK/other.log" || fail "the changed search was not reported clearly"
grep -o "gaits.csv:[0-9]*: gait [0-9]*" "$WORK/other.log" | head -1

# BC on the best 4 gaits by C_T, read from that run's gaits.csv and capture.
cat >"$WORK/bc.pbtxt" <<EOF
name: "bc-from-gaits"
env { fish { resolution: 16 reynolds: 6000 control_dt: 0.01 spin_up_time: 1.0 } max_steps: 200 }
job { mode: BC bc_gait_run: "$RUN" gait_search { keep_best: 4 rank_by: CT } }
bc { epochs: 5 }
learner { threads: 1 }
EOF
"$BIN/fishrl-learner" --config "$WORK/bc.pbtxt" --run-dir "$WORK/bc" --bind "$EP" >"$WORK/bc.log" 2>&1 ||
  fail "BC on the best gaits failed"
grep -q "BC reference: the best 4 gaits by CT of $RUN: 4 episodes (800 frames)" "$WORK/bc.log" ||
  fail "BC did not train on the 4 best gaits' 800 frames"
[[ -s $WORK/bc/bc_progress.csv ]] || fail "no bc_progress.csv"
grep -q "running .* again" "$WORK/bc.log" && fail "BC re-ran gaits its search captured in the same env"
echo "BC trained on the best 4 gaits (800 frames)"

# Without the capture (not copied with gaits.csv, or capture off) BC runs the 4 gaits again through the workers,
# on the search's seeds: the same episodes bit for bit, so the same fit, epoch by epoch.
mv "$RUN/capture.fishrec" "$WORK/capture.aside"
start_worker w3 "$WORK/w3.log"  # the search's workers left when it was done
start_worker w4 "$WORK/w4.log"
"$BIN/fishrl-learner" --config "$WORK/bc.pbtxt" --run-dir "$WORK/bc-rerun" --bind "$EP" >"$WORK/bc-rerun.log" 2>&1 ||
  fail "BC without the search's capture failed"
grep -q "BC: running 4 of them again in this run's env (4 not in $RUN/capture.fishrec, which does not exist)" \
  "$WORK/bc-rerun.log" || fail "BC did not say it runs the 4 gaits again"
cmp -s "$WORK/bc/bc_progress.csv" "$WORK/bc-rerun/bc_progress.csv" ||
  fail "BC on the re-run gaits fitted differently from BC on their captured episodes"
echo "BC without the capture re-ran the 4 gaits and fitted the same, epoch by epoch"

# A capture of another env (here: no pressure sensors in the BC run) holds other observations: run again too.
mv "$WORK/capture.aside" "$RUN/capture.fishrec"
sed 's/spin_up_time: 1.0 }/spin_up_time: 1.0 pressure_sensors: false }/' "$WORK/bc.pbtxt" >"$WORK/bc7.pbtxt"
cmp -s "$WORK/bc.pbtxt" "$WORK/bc7.pbtxt" && fail "test setup: the 7-observation config is the same"
start_worker w5 "$WORK/w5.log"
"$BIN/fishrl-learner" --config "$WORK/bc7.pbtxt" --run-dir "$WORK/bc7" --bind "$EP" >"$WORK/bc7.log" 2>&1 ||
  fail "BC in another env than the search's failed"
grep -q "running 4 of them again in this run's env (0 not in .*; 4 captured in another env, first difference: .*pressure_sensors" \
  "$WORK/bc7.log" || fail "BC did not say the capture is of another env"
grep -q "BC done: .* (600 / 200 frames)" "$WORK/bc7.log" || fail "BC in the other env did not fit on the 4 gaits' 800 frames"
echo "BC in another env than the search's re-ran the 4 gaits in its own env"

# Another preference: the same episodes re-weighed (learner/gait_rescore.h), nothing run again.
"$BIN/fishrl-gaits" --run-dir "$RUN" --beta 0.2 --top 4 --out "$WORK/beta02.csv" >"$WORK/rank.log" 2>&1 ||
  fail "ranking the search for beta 0.2 failed: $(cat "$WORK/rank.log")"
grep -q "the 12 gaits of $RUN (alpha 1 beta 1) re-scored for alpha 1 beta 0.2" "$WORK/rank.log" ||
  fail "fishrl-gaits --beta did not say it re-scored: $(cat "$WORK/rank.log")"
[[ $(($(wc -l <"$WORK/beta02.csv") - 1)) == "$TOTAL" ]] || fail "--out did not write the $TOTAL gaits"
sed -n '/rank /,$p' "$WORK/rank.log" | head -5
top=$(awk '$1 == "1" {print $2}' "$WORK/rank.log")
params=$(awk -F, -v g="$top" '$1 == g {print $2","$3","$4","$5","$6","$7","$8","$9","$10}' "$WORK/beta02.csv")
rescored=$(awk -F, -v g="$top" '$1 == g {print $16}' "$WORK/beta02.csv")
sed 's/spin_up_time: 1.0 }/spin_up_time: 1.0 beta: 0.2 }/; s/rank_by: CT/rank_by: RETURN/' "$WORK/bc.pbtxt" >"$WORK/bc-beta.pbtxt"
"$BIN/fishrl-episode" --config "$WORK/bc-beta.pbtxt" --gait "$params" >"$WORK/episode-beta.json" 2>/dev/null ||
  fail "fishrl-episode of gait $top at beta 0.2 failed"
ran=$(tail -1 "$WORK/episode-beta.json" | sed 's/.*"return": *\([-0-9.e+]*\).*/\1/')
awk -v a="$rescored" -v b="$ran" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-6 * (1 + (b < 0 ? -b : b))) }' ||
  fail "gait $top: re-scored return $rescored, run at beta 0.2: $ran"
echo "gait $top at beta 0.2: re-scored $rescored, run again $ran"
"$BIN/fishrl-learner" --config "$WORK/bc-beta.pbtxt" --run-dir "$WORK/bc-beta" --bind "$EP" >"$WORK/bc-beta.log" 2>&1 ||
  fail "BC at beta 0.2 on the beta-1 search failed"
grep -q "BC: the 12 gaits of $RUN (alpha 1 beta 1) re-scored for alpha 1 beta 0.2" "$WORK/bc-beta.log" ||
  fail "BC at beta 0.2 did not re-score the search"
grep -q "BC reference: the best 4 gaits by RETURN of $RUN: 4 episodes (800 frames) from its capture" "$WORK/bc-beta.log" ||
  fail "BC at beta 0.2 did not take the 4 best gaits' 800 frames from the capture"
grep -q "running .* again" "$WORK/bc-beta.log" && fail "BC at beta 0.2 re-ran gaits whose motion the capture holds"
echo "BC at beta 0.2 ranked the beta-1 search for its preference and took the episodes from its capture"

# What cannot work is refused with what to do.
"$BIN/fishrl-gaits" --run-dir "$RUN" >"$WORK/noconf.log" 2>&1 && fail "fishrl-gaits without --config or --beta ran"
grep -q "config is required" "$WORK/noconf.log" || fail "no --config: not said: $(cat "$WORK/noconf.log")"
"$BIN/fishrl-gaits" --config "$CFG" --run-dir "$RUN" --beta 0.2 >"$WORK/both.log" 2>&1 && fail "--config with --beta ran"
grep -qi "excludes" "$WORK/both.log" || fail "--config with --beta: not said: $(cat "$WORK/both.log")"
mv "$RUN/capture.fishrec" "$WORK/capture.aside"
"$BIN/fishrl-gaits" --run-dir "$RUN" --beta 0.2 >"$WORK/nocap.log" 2>&1 && fail "re-scored without a capture"
grep -q "capture.fishrec does not exist. Copy the search's capture.fishrec" "$WORK/nocap.log" ||
  fail "no capture: not said: $(cat "$WORK/nocap.log")"
mv "$WORK/capture.aside" "$RUN/capture.fishrec"

# The optimiser: the same search as 4 Sobol points over the tail's amplitude, omega and the tail's phase, then 8
# CMA-ES candidates in generations of 4 (in parallel on the 2 workers).
OPT=$WORK/opt.pbtxt
sed -e 's/method: GRID/method: SOBOL samples: 4/' -e 's/ points: [0-9]*//' \
  -e 's/pareto_every_s: 5/pareto_every_s: 5 optimiser { budget: 8 lambda: 4 }/' "$CFG" >"$OPT"
grep -q "optimiser { budget: 8" "$OPT" || fail "test setup: no optimiser in $OPT"
ORUN=$WORK/opt-run
OTOTAL=12
orows() { if [[ -f $1/gaits.csv ]]; then echo $(($(wc -l <"$1/gaits.csv") - 1)); else echo 0; fi; }
start_learner "$OPT" "$ORUN" "$WORK/opt1.log"
start_worker w6 "$WORK/w6.log"; W6=$LAST_WORKER
start_worker w7 "$WORK/w7.log"; W7=$LAST_WORKER
wait_for "[[ \$(orows $ORUN) -ge 5 ]]" 90 || fail "the optimiser's first gait did not finish"
kill -STOP "$W6" "$W7"
sleep 0.5
obefore=$(orows "$ORUN")
((obefore > 4 && obefore < OTOTAL)) || fail "$obefore rows at the kill: not inside the optimiser"
kill -9 "$LEARNER"
wait "$LEARNER" 2>/dev/null || true
cp "$ORUN/gaits.csv" "$WORK/opt_before.csv"
start_learner "$OPT" "$ORUN" "$WORK/opt2.log"
grep -q "the optimiser (CMA-ES, lambda 4, .*; $((obefore - 4)) resumed (now cmaes " "$WORK/opt2.log" ||
  fail "the optimiser did not resume from its $((obefore - 4)) rows"
kill -CONT "$W6" "$W7"
wait_for "! kill -0 $LEARNER 2>/dev/null" 90 || fail "the resumed optimiser did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc (optimiser)"
[[ $(orows "$ORUN") == "$OTOTAL" ]] || fail "gaits.csv has $(orows "$ORUN") rows, expected $OTOTAL"
[[ $(tail -n +2 "$ORUN/gaits.csv" | cut -d, -f1 | sort -un | tr '\n' ' ') == "0 1 2 3 4 5 6 7 8 9 10 11 " ]] ||
  fail "the optimiser's search is not gaits 0-11 once each"
head -n $((obefore + 1)) "$ORUN/gaits.csv" | cmp -s - "$WORK/opt_before.csv" || fail "optimiser rows written before the kill changed"
accepted=$(grep -c ',gait,' "$ORUN/episodes.csv")
[[ $accepted == "$OTOTAL" ]] || fail "$accepted gait episodes accepted over both runs, expected $OTOTAL: a gait ran twice"
stages=$(tail -n +2 "$ORUN/gaits.csv" | cut -d, -f20 | sort | uniq -c | awk '{print $2 $3 ":" $1}' | tr '\n' ' ')
[[ $stages == "cmaes1:4 cmaes2:4 sobol:4 " ]] || fail "stages $stages"
grep "the optimiser ran 8 of its 8 episodes" "$WORK/opt2.log" | sed 's/.*info //'
# Not killed: the same gaits, the same results (the candidates depend on the results, not on timing).
start_learner "$OPT" "$WORK/opt-whole" "$WORK/opt3.log"
start_worker w8 "$WORK/w8.log"
start_worker w9 "$WORK/w9.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 90 || fail "the uninterrupted optimiser did not finish"
wait "$LEARNER" && rc=0 || rc=$?
[[ $rc == 0 ]] || fail "learner exit code $rc (uninterrupted optimiser)"
same() { tail -n +2 "$1/gaits.csv" | cut -d, -f1-18,20 | sort -t, -k1,1n; }
diff <(same "$ORUN") <(same "$WORK/opt-whole") >"$WORK/opt.diff" || fail "the resumed optimiser's gaits differ: $(head -5 "$WORK/opt.diff")"
echo "optimiser: $OTOTAL gaits once each ($obefore before the kill), the same as a search not killed"
echo "1 passed, 0 failed"
