#!/usr/bin/env bash
# The figures of one finished pipeline run, into the run directory:
#   training_curves.png, pareto.png          (tools/plots/plot_study.py; needs python3-matplotlib)
#   flow-ppo-final/, flow-best-gait/         (fishrl-flow on summary.json's "PPO final" and on the best gait:
#                                             vorticity with pressure arrows, wake profiles, energy per link,
#                                             midline envelope and link angles)
#   deploy/figures.sh RUN_DIR [--bin DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RUN=${1:?usage: deploy/figures.sh RUN_DIR [--bin DIR]}
BIN=$ROOT/build/bin
[[ "${2:-}" == "--bin" ]] && BIN=$3
[[ -f "$RUN/config.pbtxt" ]] || { echo "figures.sh: $RUN has no config.pbtxt (not a run directory)" >&2; exit 2; }
PY=python3
/usr/bin/python3 -c "import matplotlib" 2>/dev/null && PY=/usr/bin/python3  # Debian's matplotlib, not a pyenv's
if "$PY" -c "import matplotlib" 2>/dev/null; then
  "$PY" "$ROOT/tools/plots/plot_study.py" "$RUN" >/dev/null || echo "[figures] plot_study.py failed" >&2
else
  echo "[figures] python3-matplotlib missing: training curves and Pareto plot skipped" >&2
fi
if compgen -G "$RUN/ckpt_*.fishckpt" >/dev/null; then
  # The final policy is summary.json's "PPO final" (the best of the evaluated checkpoints, not always the latest):
  # "what":"/abs/path/ckpt_N.fishckpt (best of K checkpoints, deterministic)". Looked up by file name in RUN (a
  # study directory may have been moved), then as written; without a summary, the run's latest checkpoint.
  ckpt=$RUN
  final=$(grep -o '"final_eval":{"label":"[^"]*","what":"[^"]*"' "$RUN/summary.json" 2>/dev/null \
    | sed 's/.*"what":"//; s/"$//; s/ (\(best of\|every one of\) .*//' || true)
  if [[ -n "$final" && -f "$RUN/$(basename "$final")" ]]; then
    ckpt=$RUN/$(basename "$final")
  elif [[ -n "$final" && -f "$final" ]]; then
    ckpt=$final
  elif [[ -n "$final" ]]; then
    echo "[figures] PPO final checkpoint $final not found: analysing the latest checkpoint instead" >&2
  fi
  "$BIN/fishrl-flow" --config "$RUN/config.pbtxt" --checkpoint "$ckpt" --out-dir "$RUN/flow-ppo-final" >"$RUN/flow-ppo-final.json" \
    || echo "[figures] fishrl-flow on the final policy failed" >&2
fi
if [[ -f "$RUN/summary.json" ]]; then
  # "what":"A=(a1, a2, a3, a4) omega=w p=(p1, p2, p3, p4)" of the best gait -> a1,a2,a3,a4,w,p1,p2,p3,p4
  what=$(grep -o '"best_gait":{"label":"[^"]*","what":"[^"]*"' "$RUN/summary.json" | sed 's/.*"what":"//; s/"$//' || true)
  if [[ "$what" =~ A=\(([^\)]*)\)\ omega=([^ ]*)\ p=\(([^\)]*)\) ]]; then
    gait=$(echo "${BASH_REMATCH[1]},${BASH_REMATCH[2]},${BASH_REMATCH[3]}" | tr -d ' ')
    "$BIN/fishrl-flow" --config "$RUN/config.pbtxt" --gait "$gait" --out-dir "$RUN/flow-best-gait" >"$RUN/flow-best-gait.json" \
      || echo "[figures] fishrl-flow on the best gait failed" >&2
  fi
fi
echo "[figures] $RUN: summary.md, $(cd "$RUN" && ls -1 ./*.png flow-*/*.png 2>/dev/null | wc -l) PNG figures" >&2
