#!/usr/bin/env bash
# Input files, numbers and JSON that perch must refuse (issue 14, items 5, 12, 15, 16, 17, 18): each
# command must exit with the expected code, within a timeout (no hang on a FIFO or /dev/urandom), with
# a message that names the file or option and says what was expected.
# /dev/urandom stands for /dev/zero (both endless character devices; a test elsewhere once replaced
# /dev/zero itself with a regular file on a machine where perch ran as root).
# Usage: bad_inputs_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP_WORK:-}" ] && trap - EXIT && echo "work: $work"
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# expect CODE TEXT -- ARGS...: perch ARGS exits CODE (under a 120 s timeout: figures take a while) and stderr holds TEXT.
expect() {
  local code=$1 text=$2
  shift 3
  local err
  err=$(timeout 120 "$perch" "$@" 2>&1 >/dev/null </dev/null)
  local got=$?
  if [ $got -ne "$code" ]; then
    fail "perch $* exited $got, expected $code: $err"
  elif ! grep -qF -- "$text" <<<"$err"; then
    fail "perch $* did not say \"$text\": $err"
  fi
}

# A small study whose cases come from a CSV beside it.
cat >"$work/cases.yaml" <<'YAML'
name: bad_inputs
controllers:
  - name: GTC
    type: gtc
cases_file: cases.csv
YAML
{
  echo "name,u0_mps"
  for i in $(seq 0 1999); do echo "c$i,0.0$((i % 10))"; done
} >"$work/cases.csv"

# ---- Item 15: special and oversized files are refused, with the path named, and never hang ----
mkfifo "$work/fifo"
# A mistyped option names the one most likely meant (issue 26 item 10); one too far from any names none.
expect 2 "perch mc: no such option --sampels (did you mean --samples?)" -- mc "$source_dir/configs/paper_mc.yaml" --sampels 10
expect 2 "perch replay: no such option --samples (did you mean --sample?)" -- replay "$work" --samples 3
expect 2 "perch mc: no such option --sampels (did you mean --samples?)" -- --out "$work/o" mc "$source_dir/configs/paper_mc.yaml" --sampels 10
expect 2 "perch validate: no such option --frobnicate; \`perch validate --help\` lists its options" -- validate x.yaml --frobnicate
expect 2 "perch: no such option --oot (did you mean --out?)" -- --oot x
expect 2 "$work/no_such_study.yaml: cannot open the study file for reading (No such file or directory)" -- validate "$work/no_such_study.yaml"
expect 2 "$work/fifo: is a FIFO" -- validate "$work/fifo"
expect 2 "/dev/urandom: is a character device" -- validate /dev/urandom
expect 2 "$work: is a directory" -- validate "$work"
truncate -s $((64 * 1024 * 1024 + 1)) "$work/huge.yaml"
expect 2 "larger than 64 MiB" -- validate "$work/huge.yaml"
sed 's|cases.csv|fifo|' "$work/cases.yaml" >"$work/fifo_cases.yaml"
expect 2 "fifo" -- validate "$work/fifo_cases.yaml"
sed 's|cases.csv|/dev/urandom|' "$work/cases.yaml" >"$work/zero_cases.yaml"
expect 2 "/dev/urandom" -- validate "$work/zero_cases.yaml"
expect 2 "$work/fifo: is a FIFO" -- gate "$source_dir/configs/gate.yaml" --baseline "$work/fifo"
expect 2 "/dev/urandom: is a character device" -- gate "$source_dir/configs/gate.yaml" --baseline /dev/urandom

# ---- Resume files: a FIFO records.chunks, an empty or missing records.csv ----
"$perch" mc "$work/cases.yaml" --quiet --no-report --out "$work/run" || fail "the cases run"
cp -r "$work/run" "$work/run_fifo"
rm "$work/run_fifo/records.chunks" && mkfifo "$work/run_fifo/records.chunks"
expect 2 "run_fifo/records.chunks: " -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run_fifo"
cp -r "$work/run" "$work/run_empty"
: >"$work/run_empty/records.csv"
expect 2 "records.csv: empty (0 bytes)" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run_empty"
cp -r "$work/run" "$work/run_missing"
rm "$work/run_missing/records.csv"
expect 2 "records.csv: missing" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run_missing"
# A folder of records schema 1 (an older perch: a "#" comment line above the header, records.chunks 1)
# is refused by --resume and by merge, saying what to do.
cp -r "$work/run" "$work/run_old"
{ echo "# perch records, schema 1; one row per sample and controller"; cat "$work/run/records.csv"; } >"$work/run_old/records.csv"
sed -i '1s/^# perch records.chunks 2/# perch records.chunks 1/' "$work/run_old/records.chunks"
expect 2 "written by an older perch" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run_old"
expect 2 "start it over with --force" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run_old"
"$perch" mc "$work/cases.yaml" --quiet --no-report --shard 1/1 --out "$work/shard_old" || fail "the shard run"
sed -i '1s/^# perch records.chunks 2/# perch records.chunks 1/' "$work/shard_old/records.chunks"
expect 2 "merge refused: " -- merge "$work/shard_old" --out "$work/merged_old"

# ---- Item 5: a resume after the cases file changed is refused, naming the file ----
# Even an edit the resolved study does not show (a comment line) is a different input file.
cp "$work/cases.csv" "$work/cases.csv.orig"
echo "# an added comment" >>"$work/cases.csv"
expect 2 "cases_file cases.csv has changed since the run" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run"
cp "$work/cases.csv.orig" "$work/cases.csv"
sed -i 's/^c7,0.07$/c7,0.5/' "$work/cases.csv"
expect 2 "cases_file cases.csv has changed since the run" -- mc "$work/cases.yaml" --quiet --no-report --resume --out "$work/run"

# ---- Item 12: numbers on the command line ----
mc_study=$source_dir/configs/paper_mc.yaml
expect 2 "--until-halfwidth" -- mc "$mc_study" --until-halfwidth nan --out "$work/nan"
expect 2 "expected an integer" -- mc "$mc_study" --samples 1e4 --out "$work/1e4"
# The option is named once: "--samples = 1e4: ...", not "--samples: --samples = 1e4: ...".
twice=$("$perch" mc "$mc_study" --samples 1e4 --out "$work/1e4" 2>&1 >/dev/null </dev/null)
if grep -qF -- "--samples: --samples" <<<"$twice"; then
  fail "perch mc --samples 1e4 names the option twice"
fi
expect 2 "expected an integer" -- mc "$mc_study" --seed 0x10 --out "$work/hex"
resolved=$("$perch" validate "$mc_study" --samples 010 2>/dev/null) || true
"$perch" mc "$mc_study" --samples 010 --seed 18446744073709551615 --quiet --no-report --out "$work/octal" ||
  fail "--samples 010 --seed 2^64-1"
grep -q "samples: 10$" "$work/octal/study.resolved.yaml" || fail "--samples 010 is not 10: $(grep samples: "$work/octal/study.resolved.yaml")"
grep -q "seed: 18446744073709551615$" "$work/octal/study.resolved.yaml" ||
  fail "--seed 2^64-1 is not kept: $(grep seed: "$work/octal/study.resolved.yaml")"
expect 2 "--seed" -- mc "$mc_study" --seed 18446744073709551616 --out "$work/seed65"
expect 2 "--seed" -- mc "$mc_study" --seed -1 --out "$work/seedneg"

# ---- Item 16: malformed JSON gives exit 2 naming the file and key ----
for k in 1 2; do
  "$perch" mc "$mc_study" --samples 40 --shard $k/2 --quiet --out "$work/shard$k" || fail "shard $k"
done
cp -r "$work/shard1" "$work/bad_shard"
/usr/bin/python3 - "$work/bad_shard/shard.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["first_sample"] = "zero"; json.dump(d, open(sys.argv[1], "w"))
PY
expect 2 "first_sample" -- merge "$work/bad_shard" "$work/shard2" --out "$work/merged_bad"
cp -r "$work/shard1" "$work/huge_shard"
/usr/bin/python3 - "$work/huge_shard/shard.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["shards"] = 2**40; json.dump(d, open(sys.argv[1], "w"))
PY
expect 2 "shards" -- merge "$work/huge_shard" "$work/shard2" --out "$work/merged_huge"
if grep -q "beyond 0 of 0" <<<"$("$perch" merge "$work/huge_shard" "$work/shard2" --out "$work/merged_huge" 2>&1)"; then
  fail "shards: 2^40 still says beyond 0 of 0"
fi
"$perch" mc "$mc_study" --samples 40 --quiet --out "$work/whole" --no-report || fail "whole run"
/usr/bin/python3 - "$work/whole/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["samples"] = "many"; d["variants"][0]["successes"] = "many"
json.dump(d, open(sys.argv[1], "w"))
PY
expect 2 "summary.json: field samples = \"many\" is not a count" -- report "$work/whole" --quiet
"$perch" mc "$mc_study" --samples 40 --quiet --out "$work/fifo_records" --no-report || fail "fifo_records run"
rm "$work/fifo_records/records.csv" && mkfifo "$work/fifo_records/records.csv"
expect 2 "records.csv: is a FIFO" -- report "$work/fifo_records" --quiet

baseline=$work/gate.json
cp "$source_dir/configs/baselines/gate.json" "$baseline"
/usr/bin/python3 - "$baseline" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["sample_set"]["seed"] = "seven"; json.dump(d, open(sys.argv[1], "w"), indent=2)
PY
# ---- Item 17: the checksum error does not print the checksum a forger needs ----
err=$(timeout 60 "$perch" gate "$source_dir/configs/gate.yaml" --baseline "$baseline" 2>&1 >/dev/null)
code=$?
[ $code -eq 2 ] || fail "an edited baseline exited $code: $err"
grep -q "checksum" <<<"$err" || fail "an edited baseline did not mention the checksum: $err"
expected=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["checksum"])' "$source_dir/configs/baselines/gate.json")
computed_any=$(grep -o 'fnv1a64:[0-9a-f]*' <<<"$err" | grep -v "$expected")
[ -z "$computed_any" ] || fail "the checksum error prints the computed checksum: $err"

# ---- Item 18: rare on a study without a random perturbation ----
printf 'monte_carlo:\n  perturbations:\n    u0_mps: !Fixed {value: 0.1}\n' >"$work/fixed.yaml"
expect 2 "has only fixed ones (u0_mps)" -- rare "$work/fixed.yaml" --controller GTC --samples 10
expect 2 "needs a random perturbation" -- rare "$source_dir/configs/paper_cases.yaml" --controller GTC --samples 10

[ $failures -eq 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "all bad inputs refused"
