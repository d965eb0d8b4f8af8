#!/usr/bin/env bash
# Without --out, every command writes its own sub-folder of perch-out/<study>/ (issue 26, item 8):
# `perch cases` after `perch replay` exited 2, because both used perch-out/<study>/ and replay's files
# made it non-empty. Here, in a fresh working folder: replay, cases, simulate and mc with their
# defaults, in an order where a shared folder would collide, each succeeds and writes where --help says.
# Usage: default_folders_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
config=$2/configs/paper_readings.yaml
work=$(mktemp -d /tmp/perch_default_folders.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work" || fail "cannot enter $work"
out=perch-out/paper_readings

"$perch" replay "$config" --sample 3 --controller Mod >/dev/null 2>"$work/err" || fail "replay exited $?: $(cat "$work/err")"
[ -f "$out/replay/replay_3_Mod.csv" ] || fail "replay wrote no $out/replay/replay_3_Mod.csv: $(find perch-out)"
"$perch" cases "$config" >/dev/null 2>"$work/err" || fail "cases after replay exited $?: $(cat "$work/err")"
[ -f "$out/cases/cases.csv" ] || fail "cases wrote no $out/cases/cases.csv: $(find perch-out)"
"$perch" simulate "$config" --case Case1 --controller Mod >/dev/null 2>"$work/err" || fail "simulate exited $?: $(cat "$work/err")"
[ -f "$out/simulate/trace_Case1_Mod.csv" ] || fail "simulate wrote no $out/simulate/trace_Case1_Mod.csv: $(find perch-out)"
"$perch" mc "$config" --samples 4 --threads 1 --no-report --quiet >/dev/null 2>"$work/err" || fail "mc exited $?: $(cat "$work/err")"
[ -f "$out/mc/summary.json" ] || fail "mc wrote no $out/mc/summary.json: $(find perch-out)"
# Once more, after all the others: the replay's folder is still its own.
"$perch" replay "$config" --sample 4 --controller GTC >/dev/null 2>"$work/err" || fail "replay after mc exited $?: $(cat "$work/err")"
[ -f "$out/replay/replay_4_GTC.csv" ] || fail "second replay wrote no $out/replay/replay_4_GTC.csv"
# Nothing but the commands' own sub-folders directly in perch-out/<study>.
stray=$(find "$out" -mindepth 1 -maxdepth 1 ! -name replay ! -name cases ! -name simulate ! -name mc)
[ -z "$stray" ] || fail "files outside the commands' sub-folders: $stray"
# --help says where each default goes.
"$perch" cases --help | grep -qF "perch-out/<study name>/cases" || fail "cases --help does not name its default"
"$perch" replay --help | grep -qF "perch-out/<study>/replay/replay_<sample>_<controller>.csv" || fail "replay --help"
"$perch" simulate --help | grep -qF "perch-out/<study>/simulate/trace_<case>_<controller>.csv" || fail "simulate --help"
echo "default folders: ok"
