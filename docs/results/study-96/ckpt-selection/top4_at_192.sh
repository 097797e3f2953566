#!/usr/bin/env bash
# Every checkpoint of a run at 96 cells, then the best 4 by that return at 192: the check job.refine_checkpoints 4
# makes (session 22), by hand, for a run that finished before it existed. Session 22 ran it on PTPPO-20 seed 3
# (RUN=/work/runs/study-96/ptppo-20/seed3 OUT=ptppo-20-s3 BIN=/work/study-bin-s21).
RUN=${RUN:?the run dir} OUT=${OUT:?where the JSONs go} BIN=${BIN:-build/bin}
HERE=$(cd "$(dirname "$0")" && pwd)
BIN=$BIN bash "$HERE/ckpt_evals.sh" "$RUN" "$OUT" 96
top=$(for f in $OUT/*-96.json; do python3 -c "import json,sys; d=json.load(open('$f')); print(d['return'] if not d.get('early_stop') else -1e9, '$f')"; done | sort -gr | head -4 | awk '{print $2}')
for f in $top; do
  c=$(basename $f -96.json)
  [[ -s $OUT/$c-192.json ]] && continue
  nice -n 10 "$BIN"/fishrl-episode --config "$RUN/config.pbtxt" --resolution 192 --checkpoint "$RUN/$c.fishckpt" 2>/dev/null | tail -1 > $OUT/$c-192.json.tmp && mv $OUT/$c-192.json.tmp $OUT/$c-192.json
done
echo done
