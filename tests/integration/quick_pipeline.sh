#!/usr/bin/env bash
# The whole pipeline with tiny budgets on the 16-cell grid: the quick config (the main job) with a 2-gait
# search, 100-step episodes and 2 PPO updates. gaits.csv, the BC clone, PPO checkpoints, the three evaluations
# in summary.md / summary.json, and the figures (flow figures always; the matplotlib ones when installed).
source "$(dirname "$0")/lib.sh"
tiny_quick_config "$WORK/tiny.pbtxt"
export FISHRL_CACHE_DIR="$WORK/cache"
start_learner "$WORK/tiny.pbtxt" "$WORK/run" "$WORK/learner.log"
start_worker w1 "$WORK/w1.log"
start_worker w2 "$WORK/w2.log"
wait_for "! kill -0 $LEARNER 2>/dev/null" 300 || fail "pipeline did not finish"
wait "$LEARNER" || fail "learner failed"
R=$WORK/run
[[ $(tail -n +2 "$R/gaits.csv" | wc -l) -eq 6 ]] || fail "gaits.csv should hold the 2 grid gaits and the optimiser's 4"
grep -q "^| best trig gait (equal budget) | -\?[0-9]" "$R/summary.md" || fail "summary.md lacks the equal-budget gait"
[[ -f "$R/bc/ckpt_000000000.fishckpt" ]] || fail "no BC checkpoint"
ls "$R"/ckpt_*.fishckpt >/dev/null 2>&1 || fail "no PPO checkpoint"
cat "$R/summary.md"
for row in "best trig gait" "BC start" "PPO final"; do
  grep -q "^| $row | -\?[0-9]" "$R/summary.md" || fail "summary.md lacks the row '$row'"
done
grep -q '"final_eval":{"label":"PPO final"' "$R/summary.json" || fail "summary.json lacks final_eval"
# The refinement check runs the search's other gait on the finer grid too, and says which one leads there.
grep -q "^| trig gait (rank 2) | 32 | -\?[0-9]" "$R/summary.md" || fail "summary.md lacks the runner-up gait at 32 cells"
grep -q "^At 32 cells per L\*: \(the training grid's best gait is still\|of the search's best 2 gaits\)" "$R/summary.md" \
  || fail "summary.md does not say which of the 2 gaits leads at 32 cells"
for stage in "gait search" "BC" "PPO"; do grep -q "| $stage | [0-9]* s |" "$R/summary.md" || fail "no time for $stage"; done
bash "$SRC/deploy/figures.sh" "$R" --bin "$BIN" || fail "figures.sh failed"
for f in flow-ppo-final/midline.csv flow-ppo-final/vorticity_t*.png flow-best-gait/energy_per_link.csv; do
  compgen -G "$R/$f" >/dev/null || fail "figure $f missing"
done
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  [[ -s "$R/training_curves.png" && -s "$R/pareto.png" ]] || fail "matplotlib figures missing"
fi
echo "1 passed, 0 failed"
