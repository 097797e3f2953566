#!/usr/bin/env bash
# The whole pipeline with tiny budgets on the 16-cell grid: the quick config (the main job) with a 2-gait
# search, 100-step episodes and 2 PPO updates. gaits.csv, the BC clone, PPO checkpoints, the three evaluations
# in summary.md / summary.json, and the figures (flow figures always; the matplotlib ones when installed).
source "$(dirname "$0")/lib.sh"
sed -e 's/^  max_steps: 200/  max_steps: 100/' \
    -e 's/^  total_steps: .*/  total_steps: 2000/' \
    -e 's/^    amplitude { min: 0 max: 0.02 points: 3 }.*/    amplitude { min: 0.02 max: 0.02 }/' \
    -e 's/^    amplitude { min: 0.01 max: 0.03 points: 3 }.*/    amplitude { min: 0.02 max: 0.03 points: 2 }/' \
    -e 's/^    omega { .*/    omega { min: 12.5664 max: 12.5664 }/' \
    -e 's/^    phase { min: 0 max: 3.1416 points: 2 }.*/    phase { min: 0 max: 0 }/' \
    -e 's/^    keep_best: 8/    keep_best: 2/' \
    -e 's/^  num_steps: 2000/  num_steps: 1000/' \
    "$SRC/deploy/configs/quick.pbtxt" >"$WORK/tiny.pbtxt"
grep -q "total_steps: 2000" "$WORK/tiny.pbtxt" && grep -q "points: 2 }" "$WORK/tiny.pbtxt" || fail "quick.pbtxt changed shape: update this test's edits"
export FISHRL_CACHE_DIR="$WORK/cache"
start_learner "$WORK/tiny.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
start_worker w2 "$WORK/w2.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 300 || fail "pipeline did not finish"
wait "$LEARNER" || fail "learner failed"
R=$WORK/run
[[ $(tail -n +2 "$R/gaits.csv" | wc -l) -eq 2 ]] || fail "gaits.csv should hold the 2 gaits"
[[ -f "$R/bc/ckpt_000000000.fishckpt" ]] || fail "no BC checkpoint"
ls "$R"/ckpt_*.fishckpt >/dev/null 2>&1 || fail "no PPO checkpoint"
cat "$R/summary.md"
for row in "best trig gait" "BC start" "PPO final"; do
  grep -q "^| $row | -\?[0-9]" "$R/summary.md" || fail "summary.md lacks the row '$row'"
done
grep -q '"final_eval":{"label":"PPO final"' "$R/summary.json" || fail "summary.json lacks final_eval"
for stage in "gait search" "BC" "PPO"; do grep -q "| $stage | [0-9]* s |" "$R/summary.md" || fail "no time for $stage"; done
bash "$SRC/deploy/figures.sh" "$R" --bin "$BIN" || fail "figures.sh failed"
for f in flow-ppo-final/midline.csv flow-ppo-final/vorticity_t*.png flow-best-gait/energy_per_link.csv; do
  compgen -G "$R/$f" >/dev/null || fail "figure $f missing"
done
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  [[ -s "$R/training_curves.png" && -s "$R/pareto.png" ]] || fail "matplotlib figures missing"
fi
echo "1 passed, 0 failed"
