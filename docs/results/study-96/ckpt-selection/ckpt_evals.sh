#!/usr/bin/env bash
# Every checkpoint of a run, deterministic, at each grid given: is the training grid's pick also the finer grid's?
#   [BIN=DIR] ckpt_evals.sh RUN_DIR OUT_DIR CELLS...   (one JSON a checkpoint and grid: OUT_DIR/<ckpt>-<cells>.json)
RUN=$1; OUT=$2; shift 2
mkdir -p "$OUT"
for c in "$RUN"/ckpt_*.fishckpt; do
  for r in "$@"; do
    f="$OUT/$(basename "$c" .fishckpt)-$r.json"
    [[ -s "$f" ]] && continue
    nice -n 10 "${BIN:-build/bin}"/fishrl-episode --config "$RUN/config.pbtxt" --resolution "$r" --checkpoint "$c" 2>/dev/null | tail -1 > "$f.tmp" && mv "$f.tmp" "$f"
  done
done
echo done
