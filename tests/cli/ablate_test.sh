#!/usr/bin/env bash
# perch ablate end to end: the files, the table, the study it ran (perch mc of its study.resolved.yaml
# gives every variant's success count of ablation.json: the variants are the intended controllers
# and ran on the same samples), a controller that is not there and no controller at all (exit 2),
# the output-folder rules (a folder that is not perch's, exit 2), and Ctrl-C (exit 130, ablation.json
# "complete": false).
# Usage: ablate_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
config=$2/configs/paper_mc.yaml
work=$(mktemp -d /tmp/perch_ablate.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
py=/usr/bin/python3

"$perch" ablate "$config" --controller Mod --samples 48 --threads 2 --out "$work/a" >"$work/a.txt" 2>"$work/a.err" ||
  fail "ablate exited $?: $(cat "$work/a.err")"
for f in ablation.json study.resolved.yaml run_info.json index.html; do
  [ -s "$work/a/$f" ] || fail "no $f"
done
grep -q "Mod~mix=moment_first" "$work/a.txt" || fail "the table names no moment_first variant: $(cat "$work/a.txt")"
grep -q "<td>Mod~pc=planned</td>" "$work/a/index.html" || fail "index.html has no row for the planned attitude"
"$py" - "$work/a/ablation.json" <<'PY' || fail "ablation.json"
import json, sys
a = json.load(open(sys.argv[1]))
assert a["complete"] and a["samples"] == 48 and a["mode"] == "one_at_a_time", a
assert [v["name"] for v in a["variants"]][0] == "Mod" and len(a["variants"]) == 7
assert sorted(c for v in a["variants"][1:] for c in v["changed"]) == sorted(
    ["mixer", "pitch_command", "lag_compensation", "acceleration_feedforward", "pitch_accel_feedforward",
     "initial_rotors"])
for v in a["variants"]:
    lo, hi = v["wilson_95"]
    assert lo <= v["success_rate"] <= hi, v
PY

# The study it ran is runnable as it is, and gives the same counts on the same samples.
"$perch" mc "$work/a/study.resolved.yaml" --threads 1 --quiet --no-report --records none --out "$work/mc" \
  2>"$work/mc.err" || fail "perch mc of the ablation's study: $(cat "$work/mc.err")"
"$py" - "$work/a/ablation.json" "$work/mc/summary.json" <<'PY' || fail "perch mc of the ablation's study disagrees"
import json, sys
a = json.load(open(sys.argv[1]))
s = json.load(open(sys.argv[2]))
mine = {v["name"]: v["successes"] for v in a["variants"]}
theirs = {v["name"]: v["successes"] for v in s["variants"]}
assert mine == theirs, (mine, theirs)
assert len(set(mine.values())) > 1, "the choices must change something for this to mean anything"
PY

"$perch" ablate "$config" --controller Nope --samples 8 --out "$work/b" 2>"$work/b.err"
[ $? -eq 2 ] || fail "an unknown controller must exit 2"
grep -q "controller Nope: no such controller" "$work/b.err" || fail "message: $(cat "$work/b.err")"
"$perch" ablate "$config" --samples 8 --out "$work/c" 2>"$work/c.err"
[ $? -eq 2 ] || fail "no controller must exit 2"
grep -q "Expected --controller NAME (one of GTC, Mod, LQR, LQR-x) or ablation.controller" "$work/c.err" ||
  fail "message: $(cat "$work/c.err")"
mkdir -p "$work/foreign" && echo mine >"$work/foreign/notes.txt"
"$perch" ablate "$config" --controller GTC --samples 8 --out "$work/foreign" 2>"$work/f.err"
[ $? -eq 2 ] || fail "a folder that is not perch's must be refused with exit 2"
[ "$(cat "$work/foreign/notes.txt")" = mine ] || fail "the foreign folder was changed"

# Ctrl-C: the current block ends, the partial ablation is written and marked incomplete.
"$perch" ablate "$config" --controller GTC --factorial --samples 200000 --threads 2 --quiet --out "$work/int" &
pid=$!
for _ in $(seq 1 500); do
  [ -f "$work/int/study.resolved.yaml" ] && break
  sleep 0.01
done
sleep 0.5
kill -INT $pid
wait $pid
code=$?
[ $code -eq 130 ] || fail "SIGINT must exit 130, not $code"
"$py" -c "
import json, sys
a = json.load(open('$work/int/ablation.json'))
assert a['complete'] is False and 0 < a['samples'] < a['planned_samples'], a['samples']
" || fail "the interrupted ablation.json"
echo "ablate_test: ok"
