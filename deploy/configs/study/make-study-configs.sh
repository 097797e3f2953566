#!/usr/bin/env bash
# Writes the study configs of this folder from base.pbtxt (the paper's method; the main job until session 7), so every one
# differs from it only in what its name says. Run it after changing base.pbtxt:
#   deploy/configs/study/make-study-configs.sh
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
QUICK=$HERE/base.pbtxt
# variant NAME "HEADER" SED_ARGS...: base.pbtxt without its header comment, renamed, edited.
variant() {
  local name=$1 header=$2
  shift 2
  {
    echo "# $header"
    echo "# Written by make-study-configs.sh from base.pbtxt (see its header for what is the project's choice);"
    echo "# run with deploy/run-study.sh."
    sed -e '/^#/d' -e "s/^name: .*/name: \"$name\"/" "$@" "$QUICK"
  } >"$HERE/$name.pbtxt"
  grep -q "^name: \"$name\"" "$HERE/$name.pbtxt" || { echo "make-study-configs: $name: edit failed" >&2; exit 1; }
}
variant ptppo-20 "PTPPO-20 (the paper's method): BC pre-training, transformer, 20 observations (with pressures)" -e ''
variant tppo-20 "TPPO-20: no pre-training (PPO from fresh weights), transformer, 20 observations; the gait search runs for the comparison only" \
  -e 's/^  eval_episodes: 1/  eval_episodes: 1\n  pipeline_bc: false/' \
  -e 's/^  freeze_obs_norm: true/  freeze_obs_norm: false  # nothing to keep: the normaliser learns from PPO'"'"'s own episodes/'
variant ptppo-7 "PTPPO-7: BC pre-training, transformer, 7 observations (no pressures)" \
  -e 's/alpha: 1 beta: 0.05 }/alpha: 1 beta: 0.05 pressure_sensors: false }/'
variant pmppo "PMPPO: BC pre-training, MLP on the current observation only (20 numbers)" \
  -e 's/^policy { .*/policy { arch: MLP hidden: 64 mlp_layers: 2 squash: TANH }/'
variant pref-thrust "Preference for thrust: beta 0.02 (PTPPO-20)" -e 's/beta: 0.05 }/beta: 0.02 }/'
variant pref-balanced "Balanced preference: beta 0.05 (PTPPO-20; the main job's)" -e ''
variant pref-efficiency "Preference for efficiency: beta 0.08 (PTPPO-20)" -e 's/beta: 0.05 }/beta: 0.08 }/'
# The paper's update cadence (its Fig. 2: an update at the end of each episode); one learner version of lag
# lets the second worker run an episode while the first one's update trains; a checkpoint every 50 updates
# is every 10k frames, as the rounds of 2000 frames checkpoint every 5.
# 60k steps (300 to 500 episodes) show when C_T turns positive (the paper: ~200 episodes for TPPO); an update
# per episode costs the learner about a second here, so these runs are learner-bound.
cadence='s/^  freeze_obs_norm: \(.*\)/  episodes_per_update: 1\n  freeze_obs_norm: \1/;s/^  total_steps: 150000/  total_steps: 60000/'
variant ptppo-20-ep1 "PTPPO-20 with the paper's cadence: one PPO update after every episode" -e "$cadence" \
  -e 's/^learner { checkpoint_every: 5 /learner { max_policy_lag: 1 checkpoint_every: 50 /'
variant tppo-20-ep1 "TPPO-20 with the paper's cadence: one PPO update after every episode" \
  -e 's/^  freeze_obs_norm: true/  freeze_obs_norm: false/' -e "$cadence" \
  -e 's/^learner { checkpoint_every: 5 /learner { max_policy_lag: 1 checkpoint_every: 50 /' -e 's/^  eval_episodes: 1/  eval_episodes: 1\n  pipeline_bc: false/'
echo "make-study-configs: wrote $(ls "$HERE"/*.pbtxt | wc -l) configs in $HERE"
# at_grid DIR CELLS OUT HEADER SRC [SED_ARGS...]: ../study/SRC.pbtxt at CELLS cells per L*, edited by SED_ARGS, as
# DIR/OUT.pbtxt under the header line HEADER.
at_grid() {
  local dir=$1 cells=$2 out=$3 header=$4 src=$5
  shift 5
  {
    echo "# $header"
    echo "# Written by deploy/configs/study/make-study-configs.sh from ../study/$src.pbtxt; run with deploy/run-study.sh."
    sed -e '/^#/d' -e "s/resolution: 32 /resolution: $cells /" "$@" "$HERE/$src.pbtxt"
  } >"$dir/$out.pbtxt"
  grep -q "resolution: $cells " "$dir/$out.pbtxt" || { echo "make-study-configs: $out ($cells): edit failed" >&2; exit 1; }
}
title() { sed -n 1s/^#\ //p "$HERE/$1.pbtxt"; }  # the variant's header line
# The resolved study (issue 11): the four ablations and the two other preferences at 48 cells per L*, checked
# at 96 (refine_factors 2); everything else as above. PTPPO-20 is the balanced preference, so pref-balanced is
# not written twice.
R48=$HERE/../study-48
mkdir -p "$R48"
for name in ptppo-20 tppo-20 ptppo-7 pmppo pref-thrust pref-efficiency; do
  at_grid "$R48" 48 "$name" "48 cells per L* (the resolved study; refinement check at 96): $(title $name)" "$name"
done
# BC from the best gait alone (the paper clones "various trigonometric data"; at 48 cells the clone of the best 8
# drifts into the link limit, docs/pipeline.md): the project's variant of PTPPO-20 and of the two preferences
# (the best gait by each config's own reward).
for name in ptppo-20 pref-thrust pref-efficiency; do
  at_grid "$R48" 48 "$name-best1" "48 cells per L*: $(title $name), with BC on the best gait only (keep_best 1), the project's variant" \
    "$name" -e "s/^name: .*/name: \"$name-best1\"/" -e 's/keep_best: 8/keep_best: 1/'
  grep -q 'keep_best: 1$' "$R48/$name-best1.pbtxt" || { echo "make-study-configs: $name-best1: edit failed" >&2; exit 1; }
done
echo "make-study-configs: wrote $(ls "$R48"/*.pbtxt | wc -l) configs in $R48"
# Trained on the paper's grid (96 cells per L*, checked at 192): at 48 cells the 13 pressures are a third off
# their 96-cell values, so a pressure-reading policy cannot be judged there (docs/pipeline.md, "Pressure
# observations on the training grid"). The four ablations with the 48-cell study's budget (about 70 min a run
# on 2 cores); the best-gait PTPPO-20 with the 60k steps it was run with in session 17.
R96=$HERE/../study-96
mkdir -p "$R96"
header96="96 cells per L* (the paper's training grid; refinement check at 192)"
# The two other preferences (the paper's Pareto figure: PTPPO-20 at other reward weights) with the same budget;
# each ranks the gaits by its own reward, so it runs its own search (run-study.sh --gaits-from would warn).
for name in ptppo-20 ptppo-7 tppo-20 pmppo pref-thrust pref-efficiency; do
  at_grid "$R96" 96 "$name" "$header96: $(title $name)" "$name"
done
at_grid "$R96" 96 ptppo-20-best1 "$header96: $(title ptppo-20), with BC on the best gait only (keep_best 1)" ptppo-20 \
  -e 's/^name: .*/name: "ptppo-20-best1"/' -e 's/keep_best: 8/keep_best: 1/' \
  -e 's/^  total_steps: 150000/  total_steps: 60000  # 300 episodes: the budget of session 17'"'"'s runs (the others: 150000)/'
grep -q 'total_steps: 60000' "$R96/ptppo-20-best1.pbtxt" || { echo "make-study-configs: ptppo-20-best1 (96): edit failed" >&2; exit 1; }
echo "make-study-configs: wrote $(ls "$R96"/*.pbtxt | wc -l) configs in $R96"
