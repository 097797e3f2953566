#!/usr/bin/env bash
# deploy/run-study.sh's plan on a hand-made study (--dry-run: nothing runs, nothing is written): a seed range, a
# finished run skipped, a started one resumed, --gaits-from added to new runs' job block (and not where a config
# names its own search), the bad inputs refused with exit 2; then deploy/study-summary.sh's table over runs of two
# summary.csv widths.
source "$(dirname "$0")/lib.sh"
RS="$SRC/deploy/run-study.sh"
mkdir -p "$WORK/search" "$WORK/study/alpha/seed2" "$WORK/study/alpha/seed3" "$WORK/nogaits"
echo "index,return" >"$WORK/search/gaits.csv"
printf 'name: "alpha"\nseed: 9\njob {\n  mode: PIPELINE\n}\n' >"$WORK/alpha.pbtxt"
printf 'name: "beta"\njob { mode: BC bc_gait_run: "/elsewhere" }\n' >"$WORK/beta.pbtxt"
printf 'name: "gamma"\nenv { max_steps: 10 }\n' >"$WORK/gamma.pbtxt"
echo "name" >"$WORK/study/alpha/seed2/summary.csv"
echo 'seed: 3' >"$WORK/study/alpha/seed3/config.pbtxt"
before=$(find "$WORK" | sort | md5sum)

bash "$RS" --out "$WORK/study" --seeds 2-4 --gaits-from "$WORK/search" --dry-run "$WORK/alpha.pbtxt" \
  "$WORK/beta.pbtxt" >"$WORK/plan.log" 2>&1 || fail "dry run failed: $(cat "$WORK/plan.log")"
grep -q "alpha seed 2: done before, skipped" "$WORK/plan.log" || fail "finished seed 2 not skipped"
grep -q "alpha seed 3: resuming" "$WORK/plan.log" || fail "started seed 3 not resumed"
grep -q "alpha seed 4 -> $WORK/study/alpha/seed4" "$WORK/plan.log" || fail "seed 4 not planned"
grep -q "alpha seed 1\|beta seed 1\|seed 5" "$WORK/plan.log" && fail "a seed outside 2-4 planned"
# alpha seed 4's config: the seed rewritten, bc_gait_run first in its job block, absolute.
sed -n '/^--- .*alpha\/seed4/,/^---\|^\[/p' "$WORK/plan.log" >"$WORK/alpha4.txt"
grep -qx 'seed: 4' "$WORK/alpha4.txt" || fail "alpha seed 4 not given seed 4: $(cat "$WORK/alpha4.txt")"
grep -q 'seed: 9' "$WORK/alpha4.txt" && fail "alpha's own seed kept"
[[ $(grep -A1 '^job {' "$WORK/alpha4.txt" | tail -1) == "  bc_gait_run: \"$WORK/search\""* ]] ||
  fail "bc_gait_run not added to alpha's job: $(cat "$WORK/alpha4.txt")"
# beta names its own search: kept, and beta gets a seed line it did not have.
sed -n '/^--- .*beta\/seed2/,/^---\|^\[/p' "$WORK/plan.log" >"$WORK/beta2.txt"
grep -qx 'seed: 2' "$WORK/beta2.txt" || fail "beta seed 2 has no seed line"
grep -q "$WORK/search" "$WORK/beta2.txt" && fail "--gaits-from overrode beta's own bc_gait_run"
grep -q 'bc_gait_run: "/elsewhere"' "$WORK/beta2.txt" || fail "beta's own bc_gait_run lost"
[[ $(find "$WORK" -path "$WORK/plan.log" -prune -o -path "$WORK/alpha4.txt" -prune -o -path "$WORK/beta2.txt" -prune \
  -o -print | sort | md5sum) == "$before" ]] || fail "--dry-run wrote into the study"

refused() {  # refused WHAT PATTERN ARGS...: run-study.sh exits 2 with PATTERN in its message
  local what=$1 pat=$2 rc=0
  shift 2
  bash "$RS" --out "$WORK/study" --dry-run "$@" >"$WORK/bad.log" 2>&1 || rc=$?
  [[ $rc == 2 ]] || fail "$what: exit $rc, not 2"
  grep -q -- "$pat" "$WORK/bad.log" || fail "$what: message lacks '$pat': $(cat "$WORK/bad.log")"
}
refused "seeds 0" "starts below seed 1" --seeds 0 "$WORK/alpha.pbtxt"
refused "seeds 3-2" "is empty" --seeds 3-2 "$WORK/alpha.pbtxt"
refused "seeds x" "count S" --seeds x "$WORK/alpha.pbtxt"
refused "no gaits.csv" "has no gaits.csv" --gaits-from "$WORK/nogaits" "$WORK/alpha.pbtxt"
refused "no job block" "top-level 'job {'" --gaits-from "$WORK/search" "$WORK/gamma.pbtxt"
refused "missing config" "no config file" "$WORK/none.pbtxt"

# The table: the header of the widest summary.csv, six significant digits, rows in path order.
printf 'name,ppo_return\nalpha,3371.123456789\n' >"$WORK/study/alpha/seed2/summary.csv"
mkdir -p "$WORK/study/alpha/seed1"
printf 'name,ppo_return,refined_return\nalpha,-1.5e-7,2.25\n' >"$WORK/study/alpha/seed1/summary.csv"
bash "$SRC/deploy/study-summary.sh" "$WORK/study" "a note" 2>"$WORK/sum.log" || fail "study-summary.sh failed"
T="$WORK/study/summary.md"
head -1 "$T" | grep -q "a note" || fail "note missing from the title: $(head -1 "$T")"
[[ $(sed -n 3p "$T") == "| run | name | ppo_return | refined_return |" ]] || fail "header: $(sed -n 3p "$T")"
[[ $(sed -n 5p "$T") == "| alpha/seed1 | alpha | -1.5e-07 | 2.25 |" ]] || fail "row 1: $(sed -n 5p "$T")"
[[ $(sed -n 6p "$T") == "| alpha/seed2 | alpha | 3371.12 |" ]] || fail "row 2: $(sed -n 6p "$T")"
rc=0
bash "$SRC/deploy/study-summary.sh" "$WORK/nogaits" 2>"$WORK/sum.log" || rc=$?
[[ $rc == 2 ]] && grep -q "none has finished" "$WORK/sum.log" || fail "a study without runs: exit $rc"
echo "PASS"
