#!/usr/bin/env bash
# plot_study.py --refined R --gaits CSV on a hand-made study whose answer is known: three gaits on the refined
# grid, three runs whose refinement checks beat, tie into and fall behind that front, one that makes drag, one
# run without a check at R (left out), and one trained at R (its own final counts). Needs Debian's
# python3-matplotlib (deploy/setup.sh installs it).
SRC=$2
source "$(dirname "$0")/python_lib.sh"
"$PY" -c "import matplotlib" 2>/dev/null || fail "needs python3-matplotlib (apt install python3-matplotlib)"
cat >"$WORK/gaits96.csv" <<'CSV'
index,A1,A2,A3,A4,omega,p1,p2,p3,p4,ct,cl,cp,eta,st,return,steps,early_stop,episode_id
0,0,0,0,0,6.28,0,0,0,0,0.90,0,5,0.15,1,3000,200,,1
1,0,0,0,0,6.28,0,0,0,0,0.50,0,2,0.25,1,2000,200,,2
2,0,0,0,0,6.28,0,0,0,0,2.00,0,9,0.40,1,9999,120,flow: non-finite,3
CSV
run() {  # run CONFIG SEED CT ETA RETURN [RESOLUTION]
  local d="$WORK/study/$1/seed$2"
  mkdir -p "$d"
  printf 'episode,ct,eta\n' >"$d/episodes.csv"
  cat >"$d/summary.json" <<JSON
{"results": [{"label": "PPO final", "ct": 0.1, "eta": 0.1, "return": 1}],
 "refined": [{"resolution": ${6:-96}, "result": {"label": "PPO final", "ct": $3, "eta": $4, "return": $5,
   "steps": 200, "early_stop": null}}]}
JSON
}
run beats 1 0.95 0.16 3500        # dominated by nobody (gait 2 stopped early and does not count)
run inside 1 0.80 0.14 2500       # dominated by gait 0 only
run behind 1 0.40 0.12 1500       # dominated by gaits 0 and 1
run drag 1 -0.30 -0.50 -4000      # makes drag: no dominance on (C_T, eta)
run unchecked 1 0.9 0.9 9000 64   # its check is at 64 cells, not 96: left out
# Trained at 96 cells (its check at 192): its own final is its 96-cell evaluation, dominated by gait 1 only.
d="$WORK/study/trained96/seed1"
mkdir -p "$d"
printf 'episode,ct,eta\n' >"$d/episodes.csv"
printf 'env {\n  fish { resolution: 96 reynolds: 6000 }\n}\n' >"$d/config.pbtxt"
cat >"$d/summary.json" <<JSON
{"final_eval": {"label": "PPO final", "ct": 0.45, "eta": 0.20, "return": 1800, "steps": 200, "early_stop": null},
 "refined": [{"resolution": 192, "result": {"label": "PPO final", "ct": 0.5, "eta": 0.2, "return": 1900}}]}
JSON
"$PY" "$SRC/tools/plots/plot_study.py" "$WORK/study" --out "$WORK/figs" --refined 96 --gaits "$WORK/gaits96.csv" \
  >"$WORK/out.txt" 2>&1 || fail "plot_study.py failed"
grep -q "against 2 gaits on 96 cells: best gait by return 0 (3000.0" "$WORK/out.txt" || fail "best gait line"
grep -q "beats/seed1: return 3500.0 (+500.0), C_T 0.950, eta 0.160, dominated by 0 gaits" "$WORK/out.txt" || fail "beats"
grep -q "inside/seed1: .* dominated by 1 gaits (the most efficient: 0," "$WORK/out.txt" || fail "inside"
grep -q "behind/seed1: .* dominated by 2 gaits (the most efficient: 1," "$WORK/out.txt" || fail "behind"
grep -q "trained96/seed1: return 1800.0 (-1200.0), C_T 0.450, eta 0.200, dominated by 1 gaits (the most efficient: 1," \
  "$WORK/out.txt" || fail "a run trained on the --refined grid: its own final"
grep -q "drag/seed1: return -4000.0 (-7000.0), .* makes drag" "$WORK/out.txt" || fail "drag"
! grep -q "unchecked" "$WORK/out.txt" || fail "a run without a 96-cell check was listed"
[[ -s "$WORK/figs/pareto_96.png" && -s "$WORK/figs/pareto.png" ]] || fail "pareto_96.png / pareto.png missing"
# Without --gaits the option is refused with the reason named.
if "$PY" "$SRC/tools/plots/plot_study.py" "$WORK/study" --out "$WORK/figs" --refined 96 >"$WORK/out.txt" 2>&1; then
  fail "--refined without --gaits was accepted"
fi
grep -q "needs --gaits" "$WORK/out.txt" || fail "--refined without --gaits: no reason given"
echo "plot_study --refined: ok"
