#!/usr/bin/env bash
# Compares two captures of tests/golden/capture.sh file by file; exit 1 on any difference.
# JSON is compared after parsing with every number printed to 6 significant digits (the tools' own
# precision before they printed through a JSON library), everything else byte for byte.
#   tests/golden/compare.sh BEFORE_DIR AFTER_DIR
set -uo pipefail
A=$1
B=$2
norm() { python3 -c 'import json,sys
def r(x):
    if isinstance(x, bool): return x
    if isinstance(x, (int, float)): return float("%.6g" % x) + 0.0  # 3 == 3.0, -0 == 0
    if isinstance(x, dict): return {k: r(v) for k, v in x.items()}
    if isinstance(x, list): return [r(v) for v in x]
    return x
print(json.dumps(r(json.load(open(sys.argv[1]))), sort_keys=True, indent=1))' "$1"; }
rc=0
for f in "$A"/*; do
  n=$(basename "$f")
  if [[ ! -f "$B/$n" ]]; then echo "missing in $B: $n"; rc=1; continue; fi
  if [[ "$n" == *.json ]]; then
    diff <(norm "$f") <(norm "$B/$n") >/dev/null || { echo "DIFFERS: $n"; diff <(norm "$f") <(norm "$B/$n") | head -5; rc=1; }
  else
    cmp -s "$f" "$B/$n" || { echo "DIFFERS: $n"; diff "$f" "$B/$n" | head -5; rc=1; }
  fi
done
for f in "$B"/*; do [[ -f "$A/$(basename "$f")" ]] || { echo "new in $B: $(basename "$f")"; rc=1; }; done
((rc == 0)) && echo "identical: $(ls "$A" | wc -l) files"
exit $rc
