#!/usr/bin/env bash
# --set KEY=VALUE on every subcommand that takes a study (issue 29): each refuses a mistyped key
# with exit 2, naming the argument and the keys that exist, before writing anything; perch mc
# records an accepted override in study.resolved.yaml, and --resume without it is refused naming
# the field (the resolved study is the run's identity).
# Usage: set_option_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$(realpath "$1")
source_dir=$(realpath "$2")
work=$(mktemp -d /tmp/perch_set.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
failures=0
mc=$source_dir/configs/paper_mc.yaml
cd "$work"

refuses() {  # refuses NAME ARGS...: exit 2 naming the --set argument, nothing written
  local name=$1; shift
  "$perch" "$@" --set monte_carlo.samplez=1 >"$work/out.txt" 2>"$work/err.txt"
  local code=$?
  [ $code -eq 2 ] || fail "$name: exit $code, expected 2"
  grep -q -- "--set monte_carlo.samplez=1: unknown key monte_carlo.samplez (known keys here: samples" "$work/err.txt" ||
    fail "$name: the refusal does not name the argument: $(cat "$work/err.txt")"
  [ ! -e "$work/perch-out" ] || fail "$name: wrote perch-out/ although its study was refused"
}
refuses validate validate "$mc"
refuses mc mc "$mc"
refuses default --out "$work/default"
refuses cases cases "$source_dir/configs/paper_cases.yaml"
refuses simulate simulate "$mc" --controller Mod
refuses replay replay "$mc" --sample 1
refuses sweep sweep "$source_dir/configs/sweep_u0_z0.yaml"
refuses ablate ablate "$mc" --controller Mod
refuses gate gate "$source_dir/configs/gate.yaml" --update-baseline "$work/base.json"
refuses sensitivity sensitivity "$mc"
refuses rare rare "$mc" --controller Mod
refuses tune tune "$mc" --controller Mod
[ ! -e "$work/base.json" ] || fail "gate wrote its baseline although its study was refused"

"$perch" mc "$mc" --set monte_carlo.samples=40 --set controllers.Mod.position_gain_Npm=9.1 --out run --quiet --no-report ||
  fail "perch mc with --set"
grep -q "^    position_gain_Npm: 9.1$" run/study.resolved.yaml || fail "study.resolved.yaml lacks the override"
rows=$(($(wc -l < run/records.csv) - 1))
[ "$rows" -eq 160 ] || fail "records.csv has $rows rows, expected 40 samples x 4 controllers"
"$perch" mc "$mc" --set monte_carlo.samples=40 --out run --resume --quiet --no-report 2>"$work/err.txt"
code=$?
[ $code -eq 2 ] || fail "--resume without the --set that started the run: exit $code, expected 2"
grep -q "position_gain_Npm" "$work/err.txt" || fail "the refused resume does not name the field: $(cat "$work/err.txt")"
"$perch" replay run --sample 1 --set monte_carlo.samples=3 >/dev/null 2>"$work/err.txt"
[ $? -eq 2 ] && grep -q -- "--set applies to a study file" "$work/err.txt" || fail "replay RUN_DIR --set is not refused"
[ $failures -eq 0 ] || exit 1
echo "set_option_test: --set on 12 entry points: PASS"
