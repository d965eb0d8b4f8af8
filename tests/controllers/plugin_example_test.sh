#!/usr/bin/env bash
# The example controller plugin (controllers/examples/pid/) the way its README walks it: perch
# installed from the build tree into a temporary prefix, the example configured and built out of
# tree against that prefix, then every command of the README run with the installed perch on the
# example's study.yaml: validate (and refusals of a mistyped option and a missing plugin, exit 2
# with the file named), mc on 1 and 2 threads and as two merged shards (byte-identical records),
# replay of a failing sample (bit for bit its row), a sweep over the plugin law's integral gain,
# tune, and the gate: a baseline of the normal build, the deliberately worse build
# (-DPERCH_EXAMPLE_WORSE=ON) failing it (exit 1, its report naming both builds; replay of the old
# run folder refused), the unchanged build passing (exit 0). Nothing is written into the source tree.
# Usage: plugin_example_test.sh BUILD_DIR SOURCE_DIR [CMAKE [CXX_COMPILER [SANITIZE]]]
# Exit 77 (skipped) when SANITIZE is ON: a sanitizer build is not installed for use outside the tree.
set -uo pipefail
build=$(realpath "$1")
source_dir=$(realpath "$2")
cmake=${3:-cmake}
cxx=${4:-}
if [ "${5:-OFF}" = ON ]; then
  echo "SKIP: a sanitizer build (PERCH_SANITIZE=ON) is not installed for use outside the tree"
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/perch_plugin_example.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
started=$SECONDS
step() { echo "[$((SECONDS - started)) s] $*"; }

# Runs a command, its output in $work/out and $work/err; fails unless it exits `want`.
expect_exit() {
  local want=$1
  shift
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq "$want" ] || fail "$* exited $got, expected $want: $(tail -5 "$work/err")"
}

source_files=$(find "$source_dir/controllers/examples" | sort)  # must be the same at the end

step "install perch into a temporary prefix"
prefix=$work/prefix
expect_exit 0 "$cmake" --install "$build" --prefix "$prefix"
perch=$prefix/bin/perch
[ -x "$perch" ] || fail "no $perch after cmake --install"

step "configure and build the example against it (out of tree)"
example=$work/pid
cp -r "$source_dir/controllers/examples/pid" "$example"
rm -rf "$example/build"  # a user's own build in the source folder is not this one
configure=(-S "$example" -B "$example/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release)
[ -n "$cxx" ] && configure+=(-DCMAKE_CXX_COMPILER="$cxx")
command -v ccache >/dev/null && configure+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
build_example() {  # build_example ON|OFF: the worse build or the normal one, into the same folder
  expect_exit 0 "$cmake" "${configure[@]}" -DPERCH_EXAMPLE_WORSE="$1"
  expect_exit 0 "$cmake" --build "$example/build" -j2
  [ -f "$example/build/example_pid.so" ] || fail "the build wrote no build/example_pid.so (study.yaml names it)"
}
build_example OFF
cd "$example" || fail "no $example"
study=$example/study.yaml

step "validate, and refusals"
expect_exit 0 "$perch" validate "$study"
grep -q "type: example_pid" "$work/out" || fail "validate does not print the plugin's entry: $(head -40 "$work/out")"
grep -q "integral_gain_Nmprads: 2" "$work/out" || fail "validate does not print example_pid's default integral gain"
# A mistyped option of the plugin's law: refused with the study's file and the key's line.
sed 's/^    type: example_pid$/&\n    integral_gain: 3/' "$study" >"$example/mistyped.yaml"
line=$(grep -n "^    integral_gain: 3$" "$example/mistyped.yaml" | cut -d: -f1)
[ -n "$line" ] || fail "the mistyped key was not planted"
expect_exit 2 "$perch" validate "$example/mistyped.yaml"
grep -qF "mistyped.yaml:$line: unknown key controllers[1].integral_gain" "$work/err" \
  || fail "the mistyped option is not refused with its file and line: $(cat "$work/err")"
expect_exit 2 "$perch" mc "$example/mistyped.yaml" --samples 4 --out "$work/never" --no-report --quiet
[ ! -e "$work/never" ] || fail "a refused study wrote $work/never"
# A plugin that is not there: refused, naming the file.
sed 's|build/example_pid.so|build/missing.so|' "$study" >"$example/missing.yaml"
expect_exit 2 "$perch" validate "$example/missing.yaml"
grep -q "missing.so" "$work/err" || fail "a missing plugin's refusal does not name it: $(cat "$work/err")"
# The plugin's types exist only where a study loads it.
grep -v "^plugins:" "$study" >"$example/no_plugins.yaml"
expect_exit 2 "$perch" validate "$example/no_plugins.yaml"
grep -q "example_pd" "$work/err" || fail "a type without its plugin: $(cat "$work/err")"

step "mc on 1 and 2 threads"
expect_exit 0 "$perch" mc "$study" --threads 1 --out mc1 --no-report --quiet
expect_exit 0 "$perch" mc "$study" --threads 2 --out mc2 --no-report --quiet
for file in records.csv summary.json failures.csv contacts.bin; do
  cmp -s "mc1/$file" "mc2/$file" || fail "$file differs between 1 and 2 threads"
done
head -1 mc1/records.csv | grep -q ",controller_pitch_error_integral_rads$" \
  || fail "records.csv has no column for example_pid's state: $(head -1 mc1/records.csv)"
# Two shards merged give the single run's records.
expect_exit 0 "$perch" mc "$study" --shard 1/2 --out shard1 --no-report --quiet
expect_exit 0 "$perch" mc "$study" --shard 2/2 --out shard2 --no-report --quiet
expect_exit 0 "$perch" merge shard1 shard2 --out merged --quiet
cmp -s mc1/records.csv merged/records.csv || fail "the merged shards' records.csv differs from the single run's"

step "replay a failing sample"
sample=$(awk -F, '$2 == "PID" { print $1; exit }' mc1/failures.csv)
[ -n "$sample" ] || fail "no failing PID sample in mc1/failures.csv to replay"
expect_exit 0 "$perch" replay mc1 --sample "$sample" --controller PID --out replay.csv --records replay_records.csv
grep -q "FAIL" "$work/out" || fail "replay of failing sample $sample does not say it fails: $(cat "$work/out")"
cmp -s <(sed -n 2p replay_records.csv) <(grep "^$sample,PID," mc1/records.csv) \
  || fail "replayed sample $sample differs from its row in records.csv"
head -1 replay.csv | grep -q "controller_pitch_error_integral_rads" || fail "the replay's trace has no state column"

step "sweep over example_pid's integral gain"
expect_exit 0 "$perch" sweep "$study" --out sweep --no-report --quiet
# Nine grid points; PID's success rate moves with its swept gain, PD's (not swept) does not.
[ "$(awk -F, '$1 == "PID"' sweep/sweep_cells.csv | wc -l)" -eq 9 ] || fail "not 9 PID cells in sweep_cells.csv"
[ "$(awk -F, '$1 == "PID" { print $9 }' sweep/sweep_cells.csv | sort -u | wc -l)" -gt 1 ] \
  || fail "PID's success rate does not change over its integral gain"
[ "$(awk -F, '$1 == "PD" { print $9 }' sweep/sweep_cells.csv | sort -u | wc -l)" -eq 1 ] \
  || fail "PD's success rate changes over PID's gain"

step "tune example_pid"
expect_exit 0 "$perch" tune "$study" --controller PID --out tune --no-report --quiet
[ -f tune/tuned.yaml ] || fail "tune wrote no tuned.yaml"
grep -q "integral_gain_Nmprads" tune/tuned.yaml || fail "tuned.yaml has no tuned integral gain"
expect_exit 0 "$perch" validate tune/tuned.yaml  # the tuned study runs as it is, its plugin included

step "gate: baseline, worse build, unchanged build"
expect_exit 0 "$perch" gate "$study" --update-baseline baseline.json
build_example ON
expect_exit 1 "$perch" gate "$study" --baseline baseline.json --report gate_worse.json
grep -q "REGRESSED: PID" "$work/out" || fail "the worse build's gate does not name PID: $(tail -5 "$work/out")"
if grep -q "REGRESSED: \(PD\|Mod\)" "$work/out"; then fail "the worse build regressed a law it did not change"; fi
# The report names both builds of PID's plugin: the baseline's hash and the current, different one.
/usr/bin/python3 -c '
import json, sys
laws = {p["variant"]: p for p in json.load(open(sys.argv[1]))["plugins"]}
pid = laws["PID"]
assert pid["type"] == "example_pid" and pid["current"]["plugin"].endswith("/build/example_pid.so"), pid
assert pid["baseline"]["hash"] != pid["current"]["hash"], pid
' gate_worse.json || fail "gate_worse.json does not record the two builds of the plugin"
# A run folder remembers its plugin: replaying mc1 with the changed library is refused.
expect_exit 2 "$perch" replay mc1 --sample "$sample" --controller PID --out replay_changed.csv
grep -q "example_pid.so" "$work/err" || fail "the changed plugin's refusal does not name it: $(cat "$work/err")"
build_example OFF
expect_exit 0 "$perch" gate "$study" --baseline baseline.json
grep -q "PASSED" "$work/out" || fail "the unchanged build's gate: $(tail -3 "$work/out")"

[ "$(find "$source_dir/controllers/examples" | sort)" = "$source_files" ] \
  || fail "the test wrote into the source tree's controllers/examples/"
step "plugin example: ok"
