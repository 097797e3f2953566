#!/usr/bin/env bash
# One table over a study's runs: OUT/summary.md, one row per OUT/<config>/seed<k>/summary.csv (the rows of those
# files, six significant digits; summary.csv keeps every digit), then the statistics over seeds of
# fishrl-study-stats OUT (margins with intervals and verdicts, domination counts, paired differences; without
# that binary, the table alone). run-study.sh calls it after its runs; call it yourself on an archived or a partly
# finished study.
#   deploy/study-summary.sh OUT [NOTE] [--bin DIR]   NOTE goes into the title line (run-study.sh: its wall time);
#                                                    DIR holds fishrl-study-stats (default build/bin)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=$ROOT/build/bin
args=()
while (($#)); do
  case "$1" in
    --bin) BIN=${2:?study-summary.sh: --bin needs a directory}; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
OUT=${args[0]:?usage: deploy/study-summary.sh OUT [NOTE] [--bin DIR]}
NOTE=${args[1]:-}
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
# The statistics over seeds after the table; the table stays if they cannot be made.
stats="statistics over seeds"
if [[ ! -x "$BIN/fishrl-study-stats" ]]; then
  echo "study-summary.sh: no $BIN/fishrl-study-stats (build it: deploy/setup.sh build): the per-run table only" >&2
  stats="no statistics: fishrl-study-stats not built"
elif md=$("$BIN/fishrl-study-stats" "$OUT"); then
  printf '\n%s\n' "$md" >>"$OUT/summary.md"
else
  echo "study-summary.sh: fishrl-study-stats $OUT failed (above): the per-run table only" >&2
  stats="no statistics: fishrl-study-stats failed"
fi
echo "study-summary.sh: $OUT/summary.md (${#files[@]} runs; $stats)" >&2
