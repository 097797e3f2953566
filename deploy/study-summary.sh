#!/usr/bin/env bash
# One table over a study's runs: OUT/summary.md, one row per OUT/<config>/seed<k>/summary.csv (the rows of those
# files, six significant digits; summary.csv keeps every digit). run-study.sh calls it after its runs; call it
# yourself on an archived or a partly finished study.
#   deploy/study-summary.sh OUT [NOTE]     NOTE goes into the title line (run-study.sh: its wall time)
set -euo pipefail
OUT=${1:?usage: deploy/study-summary.sh OUT [NOTE]}
NOTE=${2:-}
[[ -d "$OUT" ]] || { echo "study-summary.sh: no study directory '$OUT'" >&2; exit 2; }
mapfile -t files < <(find "$OUT" -name summary.csv | sort)
((${#files[@]})) || { echo "study-summary.sh: no run in '$OUT' has a summary.csv (none has finished)" >&2; exit 2; }
# The header of the widest file: runs of an older build have fewer (leading) columns.
widest=${files[0]}
for f in "${files[@]}"; do
  (($(head -1 "$f" | tr ',' '\n' | wc -l) > $(head -1 "$widest" | tr ',' '\n' | wc -l))) && widest=$f
done
{
  echo "# Study summary ($(date -u +%Y-%m-%d)${NOTE:+, $NOTE}; the rows of $OUT/*/seed*/summary.csv)"
  echo
  head -1 "$widest" | awk -F, '{ printf "| run |"; for (i = 1; i <= NF; i++) printf " %s |", $i
    printf "\n|---|"; for (i = 1; i <= NF; i++) printf "---|"; printf "\n" }'
  for f in "${files[@]}"; do
    tail -n +2 "$f" | awk -F, -v run="$(dirname "${f#"$OUT"/}")" '{ printf "| %s |", run; for (i = 1; i <= NF; i++)
      if ($i ~ /^-?[0-9]+\.[0-9]+([eE][-+]?[0-9]+)?$/) printf " %.6g |", $i; else printf " %s |", $i; printf "\n" }'
  done
} >"$OUT/summary.md"
echo "study-summary.sh: $OUT/summary.md (${#files[@]} runs)" >&2
