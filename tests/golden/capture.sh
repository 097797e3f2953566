#!/usr/bin/env bash
# Golden outputs for a refactor that must not change behaviour: run before and after, then compare.sh.
#   tests/golden/capture.sh BIN_DIR OUT_DIR
# Writes: gaits.csv/pareto.csv of the quick config's whole search (2 workers, rows sorted by index),
# one fishrl-episode JSON and per-step CSV per shipped fish config (16 cells, one fixed gait; the quick config
# also at its own grid and with an action file), and the pendulum learning curves (MLP and transformer,
# seed 3). Wall-clock fields are dropped so that two captures of the same build are identical.
set -euo pipefail
BIN=$(cd "$1" && pwd)
OUT=$2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
export OPENBLAS_NUM_THREADS=1
GAIT=0,0.02,0.03,0,12.5664,0,0,1.5,0

strip_json() { python3 -c 'import json,sys; d=json.load(sys.stdin); d.pop("wall_s", None); print(json.dumps(d, sort_keys=True, indent=1))'; }

for cfg in "$SRC"/deploy/configs/*.pbtxt "$SRC"/deploy/configs/study/*.pbtxt; do
  grep -q '^ *fish *{' "$cfg" || continue
  name=$(basename "${cfg%.pbtxt}")
  [[ "$cfg" == */study/* ]] && name=study-$name
  "$BIN/fishrl-episode" --config "$cfg" --resolution 16 --gait $GAIT --csv "$OUT/episode-$name.csv" 2>/dev/null \
    | strip_json >"$OUT/episode-$name.json"
done
"$BIN/fishrl-episode" --config "$SRC/deploy/configs/quick.pbtxt" --gait $GAIT --csv "$OUT/episode-quick-own.csv" \
  2>/dev/null | strip_json >"$OUT/episode-quick-own.json"
# The first 40 steps' actions (columns action_0..action_3, wherever the observation count puts them).
awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
         NR <= 41 { print $col["action_0"] "," $col["action_1"] "," $col["action_2"] "," $col["action_3"] }' \
  "$OUT/episode-quick-own.csv" >"$OUT/actions.txt"
sed -i 's/,/ /g' "$OUT/actions.txt"
"$BIN/fishrl-episode" --config "$SRC/deploy/configs/quick.pbtxt" --resolution 16 --actions "$OUT/actions.txt" \
  --csv "$OUT/episode-quick-actions.csv" 2>/dev/null | strip_json >"$OUT/episode-quick-actions.json"

# The pendulum learning curves: drop the seconds column (last) and the final line's wall time.
for arch in mlp transformer; do
  rc=0
  "$BIN/fishrl-ppo-pendulum" $arch 12000 3 >"$OUT/pendulum-$arch.txt" 2>&1 || rc=$?  # exit 1: bar not met
  sed -i -E 's/[[:space:]]+[0-9.]+$//; s/ seconds=[0-9.]+//' "$OUT/pendulum-$arch.txt"
  echo "exit $rc" >>"$OUT/pendulum-$arch.txt"
done

# The quick config's gait search through the service (fishrl-gaits + 2 workers).
RUN=$(mktemp -d /tmp/fishrl-golden.XXXXXX)
PORT=$((20000 + RANDOM % 12000))
"$BIN/fishrl-gaits" --config "$SRC/deploy/configs/quick.pbtxt" --run-dir "$RUN/run" --bind "tcp://127.0.0.1:$PORT" \
  >"$RUN/learner.log" 2>&1 &
L=$!
sleep 1
W=()
for i in 1 2; do "$BIN/fishrl-worker" --connect "tcp://127.0.0.1:$PORT" --id golden-w$i >"$RUN/w$i.log" 2>&1 & W+=($!); done
wait $L || { echo "gait search failed: $RUN/learner.log" >&2; kill "${W[@]}" 2>/dev/null; exit 1; }
kill "${W[@]}" 2>/dev/null || true
wait 2>/dev/null || true
for f in gaits.csv pareto.csv; do
  { head -1 "$RUN/run/$f"; tail -n +2 "$RUN/run/$f" | sort -t, -k1,1n; } >"$OUT/$f"
done
rm -rf "$RUN"
echo "golden outputs in $OUT ($(ls "$OUT" | wc -l) files)"
