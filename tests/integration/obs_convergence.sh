#!/usr/bin/env bash
# tools/plots/obs_convergence.py on hand-made episodes whose answer is known: the first observation equal on both
# grids, the second 10 % larger on the coarse one (relative rms difference 0.100 exactly), the start-up steps
# (different on purpose) left out by --skip; then a cut CSV and a single file are refused by name.
SRC=$1
source "$(dirname "$0")/python_lib.sh"
write() {  # write FILE SCALE: 60 steps, obs_0 = sin t, obs_1 = SCALE * 2 cos t; the first 10 steps are noise
  "$PY" - "$1" "$2" <<'PYEOF'
import math, sys
path, scale = sys.argv[1], float(sys.argv[2])
with open(path, "w") as f:
    f.write("step,t,obs_0,obs_1,action_0\n")
    for n in range(60):
        t = 0.1 * n
        a, b = math.sin(t), scale * 2 * math.cos(t)
        if n < 10:
            a, b = 100 * scale, -100 * scale
        f.write(f"{n},{t},{a!r},{b!r},0\n")
PYEOF
}
write "$WORK/coarse.csv" 1.1
write "$WORK/fine.csv" 1.0
"$PY" "$SRC/tools/plots/obs_convergence.py" --skip 10 --kinematic 1 "$WORK/coarse.csv" "$WORK/fine.csv" >"$WORK/out.txt" 2>&1 ||
  fail "a good pair failed"
grep -Eq "coarse.csv +.*fine.csv +0\.000 +0\.100  0\.10$" "$WORK/out.txt" || fail "expected kinematic 0.000, the rest 0.100"
head -c 120 "$WORK/fine.csv" >"$WORK/cut.csv"
if "$PY" "$SRC/tools/plots/obs_convergence.py" "$WORK/cut.csv" "$WORK/fine.csv" >"$WORK/out.txt" 2>&1; then fail "a cut CSV was accepted"; fi
grep -q "cut.csv" "$WORK/out.txt" || fail "the cut CSV is not named"
if "$PY" "$SRC/tools/plots/obs_convergence.py" "$WORK/fine.csv" >"$WORK/out.txt" 2>&1; then fail "one file was accepted"; fi
grep -q "at least two CSVs" "$WORK/out.txt" || fail "one file: no message"
echo "obs_convergence: ok"
