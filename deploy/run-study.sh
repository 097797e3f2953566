#!/usr/bin/env bash
# A study: every config x S seeds, one run after another on this machine (each with run-local.sh), then the
# figures over seeds (training_curves.png, pareto.png, pareto_bc.png) and one summary table. Run directories:
# OUT/<config name>/seed<k>/.
#   deploy/run-study.sh --out DIR [--seeds S] [--workers N] [--bin DIR] CONFIG...
# A finished run (its summary.csv exists) is skipped and a started one (its config.pbtxt exists) resumed, so an
# interrupted study continues where it stopped.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=""
SEEDS=3
WORKERS=$(nproc)
BIN=$ROOT/build/bin
CONFIGS=()
while (($#)); do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --workers) WORKERS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    -h|--help) sed -n 2,6p "$0"; exit 0 ;;
    -*) echo "run-study.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) CONFIGS+=("$1"); shift ;;
  esac
done
[[ -n "$OUT" ]] || { echo "run-study.sh: --out DIR is required" >&2; exit 2; }
((${#CONFIGS[@]})) || { echo "run-study.sh: name at least one config" >&2; exit 2; }
[[ "$SEEDS" =~ ^[0-9]+$ && "$SEEDS" -ge 1 ]] || { echo "run-study.sh: --seeds must be a positive integer" >&2; exit 2; }
for c in "${CONFIGS[@]}"; do [[ -f "$c" ]] || { echo "run-study.sh: no config file '$c'" >&2; exit 2; }; done
mkdir -p "$OUT"
t_study=$(date +%s)
for c in "${CONFIGS[@]}"; do
  name=$(sed -n 's/^name: *"\(.*\)".*/\1/p' "$c" | head -1)
  name=${name:-$(basename "$c" .pbtxt)}
  for s in $(seq "$SEEDS"); do
    dir="$OUT/$name/seed$s"
    if [[ -f "$dir/summary.csv" ]]; then
      echo "[run-study] $name seed $s: done before, skipped" >&2
      continue
    fi
    mkdir -p "$dir"
    if [[ -f "$dir/config.pbtxt" ]]; then
      t0=$(date +%s)
      echo "[run-study] $name seed $s: resuming $dir" >&2
      "$ROOT/deploy/run-local.sh" --resume --run-dir "$dir" --workers "$WORKERS" --bin "$BIN" \
        || echo "[run-study] $name seed $s FAILED (see $dir/logs/learner.log); going on" >&2
      echo "[run-study] $name seed $s took $(( $(date +%s) - t0 )) s" >&2
      continue
    fi
    # The seed is the config's; set it by rewriting the top-level `seed:` line (or adding one).
    if grep -q '^seed:' "$c"; then
      sed "s/^seed:.*/seed: $s/" "$c" >"$dir/study-config.pbtxt"
    else
      { echo "seed: $s"; cat "$c"; } >"$dir/study-config.pbtxt"
    fi
    t0=$(date +%s)
    echo "[run-study] $name seed $s -> $dir" >&2
    "$ROOT/deploy/run-local.sh" --config "$dir/study-config.pbtxt" --run-dir "$dir" --workers "$WORKERS" --bin "$BIN" \
      || echo "[run-study] $name seed $s FAILED (see $dir/logs/learner.log); going on" >&2
    echo "[run-study] $name seed $s took $(( $(date +%s) - t0 )) s" >&2
  done
done
# One table over every run: the rows of the runs' summary.csv files.
{
  echo "# Study summary ($(date -u +%Y-%m-%d), $(( $(date +%s) - t_study )) s this invocation)"
  echo
  # The header of the widest file: runs of an older build have fewer (leading) columns.
  widest=""
  for f in $(find "$OUT" -name summary.csv | sort); do
    [[ -z "$widest" || $(head -1 "$f" | tr ',' '\n' | wc -l) -gt $(head -1 "$widest" | tr ',' '\n' | wc -l) ]] && widest=$f
  done
  [[ -n "$widest" ]] && head -1 "$widest" | awk -F, '{ printf "| run |"; for (i = 1; i <= NF; i++) printf " %s |", $i; printf "\n|---|"; for (i = 1; i <= NF; i++) printf "---|"; printf "\n" }'
  for f in $(find "$OUT" -name summary.csv | sort); do
    # Six significant digits for the table (summary.csv keeps every digit).
    tail -n +2 "$f" | awk -F, -v run="$(dirname "${f#"$OUT"/}")" '{ printf "| %s |", run; for (i = 1; i <= NF; i++)
      if ($i ~ /^-?[0-9]+\.[0-9]+([eE][-+]?[0-9]+)?$/) printf " %.6g |", $i; else printf " %s |", $i; printf "\n" }'
  done
} >"$OUT/summary.md"
PY=python3
/usr/bin/python3 -c "import matplotlib" 2>/dev/null && PY=/usr/bin/python3  # Debian's matplotlib, not a pyenv's
if "$PY" -c "import matplotlib" 2>/dev/null; then
  # --pareto-bc: pareto_bc.png, the best-thrust and best-efficiency policies' link angles and midline (fishrl-flow
  # is run on those two runs' final policies where figures.sh has not); missing data only skips that figure.
  "$PY" "$ROOT/tools/plots/plot_study.py" "$OUT" --pareto-bc --bin "$BIN" || echo "[run-study] plotting failed" >&2
else
  echo "[run-study] python3-matplotlib not installed: figures skipped (CSV and summary.md are written)" >&2
fi
echo "[run-study] summary: $OUT/summary.md; figures: $OUT/*.png" >&2
