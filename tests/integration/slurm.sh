#!/usr/bin/env bash
# deploy/slurm/ on a real (single-node, 2-CPU) Slurm: the gaits-test search submitted with sbatch finishes
# with every gait once; a slower search is scancel'ed mid-way and resubmitted with the same command, and the
# second job runs only the gaits the first had not finished (their rows kept byte for byte); a study of one
# config x 2 seeds as a job array (submit-study.sh) leaves both run dirs complete. Every daemon is stopped.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/slurm_lib.sh"
trap 'slurm_stop; cleanup' EXIT
slurm_start
SB=$SRC/deploy/slurm/fishrl.sbatch
rows() { [[ -f "$1/gaits.csv" ]] && tail -n +2 "$1/gaits.csv" | wc -l || echo 0; }
unique_indices() { tail -n +2 "$1/gaits.csv" | cut -d, -f1 | sort -n | uniq | wc -l; }

# 1. One search through sbatch.
# Ports from this test's random one: the script's default comes from the job id, which a fresh test cluster
# starts at 1 every time.
id=$(sbatch --parsable --ntasks=2 --output="$WORK/job-%j.out" "$SB" --config "$SRC/deploy/configs/gaits-test.pbtxt" \
  --run-dir "$WORK/search" --bin "$BIN" --port "$PORT") || fail "sbatch refused the job"
slurm_wait "$id" 300 || fail "job $id did not finish: $(squeue -j "$id"); $(tail -5 "$WORK"/search/logs/learner-*.log)"
[[ $(rows "$WORK/search") == 12 && $(unique_indices "$WORK/search") == 12 ]] || fail "gaits.csv: $(rows "$WORK/search") rows, expected 12"
ls "$WORK/search/logs"/worker-*.log >/dev/null || fail "no worker logs"
[[ $(ls "$WORK/search/logs"/worker-*.log | wc -l) == 2 ]] || fail "expected one worker per allocated CPU (2)"
echo "sbatch search: 12 gaits, 2 workers"

# 2. scancel mid-way, resubmit: finished gaits are not run again.
sed -e 's/max_steps: 200/max_steps: 600/' "$SRC/deploy/configs/gaits-test.pbtxt" >"$WORK/slow.pbtxt"
grep -q "max_steps: 600" "$WORK/slow.pbtxt" || fail "gaits-test.pbtxt changed shape: update this test"
submit_slow() {
  sbatch --parsable --ntasks=2 --output="$WORK/job-%j.out" "$SB" --config "$WORK/slow.pbtxt" --run-dir "$WORK/slow" \
    --bin "$BIN" --port $((PORT + 1))
}
id=$(submit_slow) || fail "sbatch refused the slow job"
wait_for "[[ \$(rows '$WORK/slow') -ge 3 ]]" 300 || fail "the slow search finished no 3 gaits"
scancel "$id"
slurm_wait "$id" 60 || fail "job $id did not leave the queue after scancel"
n1=$(rows "$WORK/slow")
((n1 < 12)) || fail "the search finished ($n1 gaits) before scancel: make it slower"
cp "$WORK/slow/gaits.csv" "$WORK/gaits-at-cancel.csv"
grep -q "SIGTERM" "$WORK/job-$id.out" || fail "the batch script did not see scancel's SIGTERM"
echo "scancel after $n1 gaits"
id2=$(submit_slow) || fail "sbatch refused the resubmission"
slurm_wait "$id2" 400 || fail "resubmitted job $id2 did not finish"
log2=$(ls "$WORK/slow/logs"/learner-"$id2"-*.log)
grep -q "$n1 done in" "$log2" || fail "the resubmitted search did not start from the $n1 finished gaits: $(grep 'gait search' "$log2")"
[[ $(rows "$WORK/slow") == 12 && $(unique_indices "$WORK/slow") == 12 ]] || fail "after the resubmission: $(rows "$WORK/slow") rows"
cmp -s <(head -$((n1 + 1)) "$WORK/slow/gaits.csv") "$WORK/gaits-at-cancel.csv" || fail "rows of finished gaits changed"
echo "resubmitted: $((12 - n1)) gaits run, $n1 kept"

# 3. A study as a job array: 1 config x 2 seeds, one worker each, both tasks at once on the 2 CPUs.
aid=$("$SRC/deploy/slurm/submit-study.sh" --out "$WORK/study" --seeds 2 --ntasks-per-run 1 --bin "$BIN" \
  "$SRC/deploy/configs/gaits-test.pbtxt") || fail "submit-study.sh failed"
slurm_wait "$aid" 400 || fail "study array $aid did not finish"
for s in 1 2; do
  d=$WORK/study/gaits-test/seed$s
  [[ $(rows "$d") == 12 ]] || fail "study seed $s: $(rows "$d") gaits"
  grep -q "^seed: $s" "$d/study-config.pbtxt" || fail "study seed $s: wrong seed in its config"
done
echo "study array: 2 runs complete"
echo "1 passed, 0 failed"
