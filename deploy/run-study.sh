#!/usr/bin/env bash
# A study: every config x S seeds, one run after another on this machine (each with run-local.sh), then the
# figures over seeds (training_curves.png, pareto.png, pareto_bc.png) and one summary table. Run directories:
# OUT/<config name>/seed<k>/.
#   deploy/run-study.sh --out DIR [--seeds S|A-B] [--workers N] [--bin DIR] [--gaits-from RUN] [--dry-run] CONFIG...
#   --seeds S      seeds 1..S (default 3); A-B: seeds A..B (add seeds to a study without listing the old ones)
#   --gaits-from   a finished gait search (a run dir with gaits.csv) that every new run BCs from instead of
#                  searching again (job.bc_gait_run; a config that names its own keeps it). Its best gaits are
#                  taken from its capture where the env matches and run again in the run's env where not;
#                  a search of another alpha/beta only is re-scored for each run's preference from its capture.
#   --dry-run      say what would run, resume or be skipped, with each new run's config; write nothing
# A finished run (its summary.csv exists) is skipped and a started one (its config.pbtxt exists) resumed, so an
# interrupted study continues where it stopped. deploy/study-summary.sh OUT remakes the table alone.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=""
SEEDS=3
WORKERS=$(nproc)
BIN=$ROOT/build/bin
GAITS_FROM=""
DRY=0
CONFIGS=()
while (($#)); do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --workers) WORKERS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --gaits-from) GAITS_FROM=$2; shift 2 ;;
    --dry-run) DRY=1; shift ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    -*) echo "run-study.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) CONFIGS+=("$1"); shift ;;
  esac
done
[[ -n "$OUT" ]] || { echo "run-study.sh: --out DIR is required" >&2; exit 2; }
((${#CONFIGS[@]})) || { echo "run-study.sh: name at least one config" >&2; exit 2; }
if [[ "$SEEDS" =~ ^([0-9]+)-([0-9]+)$ ]]; then
  FIRST=${BASH_REMATCH[1]} LAST=${BASH_REMATCH[2]}
elif [[ "$SEEDS" =~ ^[0-9]+$ ]]; then
  FIRST=1 LAST=$SEEDS
else
  echo "run-study.sh: --seeds must be a count S (seeds 1..S) or a range A-B, not '$SEEDS'" >&2; exit 2
fi
((FIRST >= 1 && LAST >= FIRST)) || { echo "run-study.sh: --seeds $SEEDS is empty or starts below seed 1" >&2; exit 2; }
for c in "${CONFIGS[@]}"; do [[ -f "$c" ]] || { echo "run-study.sh: no config file '$c'" >&2; exit 2; }; done
names_search() { grep -v '^ *#' "$1" | grep -q '\bbc_gait_run:'; }  # the config sets job.bc_gait_run itself
if [[ -n "$GAITS_FROM" ]]; then
  [[ -f "$GAITS_FROM/gaits.csv" ]] || {
    echo "run-study.sh: --gaits-from $GAITS_FROM has no gaits.csv (name the run dir of a finished gait search)" >&2; exit 2; }
  GAITS_FROM=$(cd "$GAITS_FROM" && pwd)  # the learner runs elsewhere: an absolute path
  for c in "${CONFIGS[@]}"; do
    grep -q '^job {' "$c" || names_search "$c" || {
      echo "run-study.sh: --gaits-from needs a top-level 'job {' line in $c to add bc_gait_run to" >&2; exit 2; }
  done
fi
# study_config CONFIG SEED: the run's config on stdout: the seed set (the top-level `seed:` line rewritten or
# added) and, with --gaits-from, job.bc_gait_run added unless the config names one.
study_config() {
  local c=$1 s=$2 gaits=""
  [[ -n "$GAITS_FROM" ]] && ! names_search "$c" && gaits=$GAITS_FROM
  { grep -q '^seed:' "$c" || echo "seed: $s"; cat "$c"; } | sed "s/^seed:.*/seed: $s/" \
    | if [[ -n "$gaits" ]]; then
        sed "0,/^job {/s||# run-study.sh --gaits-from: BC on that search, no search of its own\njob {\n  bc_gait_run: \"$gaits\"|"
      else cat; fi
}
((DRY)) || mkdir -p "$OUT"
t_study=$(date +%s)
for c in "${CONFIGS[@]}"; do
  name=$(sed -n 's/^name: *"\(.*\)".*/\1/p' "$c" | head -1)
  name=${name:-$(basename "$c" .pbtxt)}
  for s in $(seq "$FIRST" "$LAST"); do
    dir="$OUT/$name/seed$s"
    if [[ -f "$dir/summary.csv" ]]; then
      echo "[run-study] $name seed $s: done before, skipped" >&2
      continue
    fi
    if [[ -f "$dir/config.pbtxt" ]]; then
      echo "[run-study] $name seed $s: resuming $dir" >&2
      ((DRY)) && continue
      t0=$(date +%s)
      "$ROOT/deploy/run-local.sh" --resume --run-dir "$dir" --workers "$WORKERS" --bin "$BIN" \
        || echo "[run-study] $name seed $s FAILED (see $dir/logs/learner.log); going on" >&2
      echo "[run-study] $name seed $s took $(( $(date +%s) - t0 )) s" >&2
      continue
    fi
    echo "[run-study] $name seed $s -> $dir" >&2
    if ((DRY)); then
      echo "--- $dir/study-config.pbtxt"
      study_config "$c" "$s"
      continue
    fi
    mkdir -p "$dir"
    study_config "$c" "$s" >"$dir/study-config.pbtxt"
    t0=$(date +%s)
    "$ROOT/deploy/run-local.sh" --config "$dir/study-config.pbtxt" --run-dir "$dir" --workers "$WORKERS" --bin "$BIN" \
      || echo "[run-study] $name seed $s FAILED (see $dir/logs/learner.log); going on" >&2
    echo "[run-study] $name seed $s took $(( $(date +%s) - t0 )) s" >&2
  done
done
((DRY)) && exit 0
# One table over every run (the rows of the runs' summary.csv files).
"$ROOT/deploy/study-summary.sh" "$OUT" "$(( $(date +%s) - t_study )) s this invocation" \
  || echo "[run-study] no summary table" >&2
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
