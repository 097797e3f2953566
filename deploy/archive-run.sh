#!/usr/bin/env bash
# The small, lasting part of a finished pipeline run, copied to DEST (e.g. a results folder kept in git): its
# config, summaries, the per-episode and per-gait tables, the progress files, and the two checkpoints its
# summary names (the PPO final and the BC start), so that the run's figures can be remade (plot_study.py,
# figures.sh) and its policies evaluated on other grids. Not the capture, the other checkpoints, the logs or
# the TensorBoard files (tens of MB).
#   deploy/archive-run.sh RUN_DIR DEST_DIR
set -euo pipefail
RUN=${1:?usage: deploy/archive-run.sh RUN_DIR DEST_DIR}
DEST=${2:?usage: deploy/archive-run.sh RUN_DIR DEST_DIR}
[[ -f "$RUN/summary.json" ]] || { echo "archive-run.sh: $RUN has no summary.json (not a finished pipeline run)" >&2; exit 2; }
mkdir -p "$DEST"
for f in config.pbtxt summary.json summary.md summary.csv episodes.csv gaits.csv pareto.csv progress.csv \
  bc_progress.csv flow-ppo-final.json; do
  [[ -f "$RUN/$f" ]] && cp "$RUN/$f" "$DEST/"
done
# The PPO final: "final_eval":{"label":"PPO final","what":"/abs/ckpt_N.fishckpt (best of K checkpoints, ...)"}.
final=$(grep -o '"final_eval":{"label":"[^"]*","what":"[^"]*"' "$RUN/summary.json" \
  | sed 's/.*"what":"//; s/"$//; s/ (\(best of\|every one of\) .*//' || true)
if [[ -n "$final" && -f "$RUN/$(basename "$final")" ]]; then
  cp "$RUN/$(basename "$final")" "$DEST/"
elif [[ -n "$final" ]]; then
  echo "archive-run.sh: the PPO final $final is not in $RUN: not archived" >&2
fi
if [[ -f "$RUN/bc/ckpt_000000000.fishckpt" ]]; then
  mkdir -p "$DEST/bc" && cp "$RUN/bc/ckpt_000000000.fishckpt" "$DEST/bc/"
fi
echo "archive-run.sh: $RUN -> $DEST ($(du -sh "$DEST" | cut -f1))"
