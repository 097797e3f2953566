#!/usr/bin/env bash
# A study on Slurm: one array task per config x seed (fishrl.sbatch --study-out), each a whole run with its
# own learner and workers; run dirs OUT/<config name>/seed<k>/ as with deploy/run-study.sh, so its table and
# figures (run it again with the same --out on a machine with the results) work over them. Configs are
# resolved to absolute paths, so the jobs find them from any node.
#   deploy/slurm/submit-study.sh --out DIR [--seeds S] [--ntasks-per-run M] [--bin DIR] [-- SBATCH_ARGS...] CONFIG...
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
OUT="" SEEDS=1 NTASKS=2 BIN=""
CONFIGS=() SBATCH=()
while (($#)); do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --ntasks-per-run) NTASKS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --) shift; while (($#)) && [[ "$1" == -* ]]; do SBATCH+=("$1"); shift; done ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    -*) echo "submit-study.sh: unknown option '$1'" >&2; exit 2 ;;
    *) [[ -f "$1" ]] || { echo "submit-study.sh: config $1 not found" >&2; exit 2; }
       CONFIGS+=("$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"); shift ;;
  esac
done
[[ -n "$OUT" && ${#CONFIGS[@]} -gt 0 ]] || { echo "usage: submit-study.sh --out DIR [--seeds S] CONFIG..." >&2; exit 2; }
[[ "$SEEDS" =~ ^[1-9][0-9]*$ ]] || { echo "submit-study.sh: --seeds must be a positive integer" >&2; exit 2; }
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
n=$((${#CONFIGS[@]} * SEEDS))
args=(--study-out "$OUT" --seeds "$SEEDS")
[[ -n "$BIN" ]] && args+=(--bin "$(cd "$BIN" && pwd)")
exec sbatch --parsable --array=0-$((n - 1)) --ntasks="$NTASKS" --job-name=fishrl-study \
  --output="$OUT/slurm-%A_%a.out" "${SBATCH[@]}" "$HERE/fishrl.sbatch" "${args[@]}" "${CONFIGS[@]}"
