#!/usr/bin/env bash
# The exit code of every subcommand on bad input (2) and, for every command that writes a folder, on
# a run-time failure (3): its output folder held by another perch (the lock, reports/files/output_folder.h),
# which README's "Exit codes" counts as a run-time failure. The codes come from the library's Status
# through the one table (cli/cli_support.cc, ExitCodeOf): perch sweep and ablate once exited 3 and 2
# on every failure, whatever it was. validate, schema, simulate, replay and gate write no folder: their
# file-system failures are hostile_paths_test's (a read-only mount, where the machine allows one).
# Usage: exit_codes_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
src=$2
work=$(mktemp -d /tmp/perch_exit_codes.XXXXXX)
holder=""
trap '[ -n "$holder" ] && kill "$holder" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# hold FILE: another process holds FILE's lock (flock, as perch's own lock) until killed; $holder is it.
hold() {
  (exec 9>>"$1"; flock 9; exec sleep 600) </dev/null >/dev/null 2>&1 &
  holder=$!
  for _ in $(seq 100); do flock -n "$1" true 2>/dev/null || return 0; sleep 0.1; done
  fail "could not lock $1"
}
release() { kill "$holder" 2>/dev/null; wait "$holder" 2>/dev/null; holder=""; }

# expect CODE LABEL ARGS...: perch ARGS exits CODE and says why on stderr (unless it exits 0).
expect() {
  local code=$1 label=$2
  shift 2
  timeout 120 "$perch" "$@" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "$label: exit $got, expected $code; stderr: $(tail -c 400 "$work/err")"
  [ "$code" -eq 0 ] || [ -s "$work/err" ] || fail "$label: exit $code without a message on stderr"
}

# ---- Bad input: exit 2 ----
missing="$work/missing.yaml"
printf 'name: broken\nvehicle: {mass_kg: -1}\n' >"$work/bad.yaml"
expect 2 "validate, bad study" validate "$work/bad.yaml"
expect 2 "schema, unknown option" schema --nope
expect 2 "mc, missing study" mc "$missing" --quiet --out "$work/mc_bad"
expect 2 "mc, bad --shard" mc "$src/configs/paper_mc.yaml" --shard 3/2 --quiet --out "$work/mc_bad"
expect 2 "sweep, a study without a sweep" sweep "$src/configs/paper_mc.yaml" --quiet --out "$work/sweep_bad"
expect 2 "ablate, no such controller" ablate "$src/configs/paper_mc.yaml" --controller Nope --quiet --out "$work/ab_bad"
expect 2 "cases, bad study" cases "$work/bad.yaml" --out "$work/cases_bad"
expect 2 "simulate, no such controller" simulate "$src/configs/paper_cases.yaml" --controller Nope --out "$work/t.csv"
expect 2 "replay, not a run folder" replay "$work/nowhere" --sample 0
expect 2 "report, not a results folder" report "$work"
expect 2 "merge, not a shard" merge "$work/nowhere" --out "$work/merged_bad"
expect 2 "gate, nothing to compare" gate "$src/configs/gate.yaml"
expect 2 "sensitivity, no such controller" sensitivity "$src/configs/paper_mc.yaml" --controller Nope --out "$work/s_bad"
expect 2 "rare, no such controller" rare "$src/configs/rare_mod.yaml" --controller Nope --out "$work/r_bad"
expect 2 "tune, no such controller" tune "$src/configs/paper_mc.yaml" --controller Nope --quiet --out "$work/tune_bad"

# ---- A run-time failure: exit 3, the output folder locked by another perch ----
# Finished folders for the commands that read one (report, merge).
expect 0 "mc, a finished run" mc "$src/configs/paper_mc.yaml" --samples 16 --threads 2 --quiet --no-report \
  --out "$work/done"
for k in 1 2; do
  expect 0 "mc, shard $k" mc "$src/configs/paper_mc.yaml" --samples 16 --threads 2 --quiet --shard "$k/2" \
    --out "$work/shard$k"
done
locked="$work/locked"
mkdir -p "$locked"
hold "$locked/.perch-lock"
expect 3 "mc, locked" mc "$src/configs/paper_mc.yaml" --samples 8 --quiet --out "$locked"
expect 3 "sweep, locked" sweep "$src/configs/sweep_u0_z0.yaml" --quiet --out "$locked"
expect 3 "ablate, locked" ablate "$src/configs/paper_mc.yaml" --controller Mod --samples 8 --quiet --out "$locked"
expect 3 "cases, locked" cases "$src/configs/paper_cases.yaml" --out "$locked"
expect 3 "rare, locked" rare "$src/configs/rare_mod.yaml" --controller Mod --samples 8 --out "$locked"
expect 3 "tune, locked" tune "$src/configs/paper_mc.yaml" --controller Mod --quiet --out "$locked"
expect 3 "sensitivity, locked" sensitivity "$src/configs/paper_mc.yaml" --mc-samples 0 --out "$locked"
expect 3 "merge, locked" merge "$work/shard1" "$work/shard2" --out "$locked"
release
hold "$work/done/.perch-lock"
expect 3 "report, locked" report "$work/done" --quiet
release

# ---- Bad input met while writing: exit 2, a file perch did not write where it writes one ----
# figures/ is perch's folder, but figures/criteria.json in it is the user's: perch report refuses to
# replace it. The refusal comes from the output folder's Claim, whose kind once was guessed (exit 3).
mkdir -p "$work/done/figures"
echo "mine" >"$work/done/figures/criteria.json"
expect 2 "report, a user's file where it writes one" report "$work/done" --quiet
grep -q "perch did not write it" "$work/err" || fail "report, a user's file: $(cat "$work/err")"
[ "$(cat "$work/done/figures/criteria.json")" = "mine" ] || fail "report replaced the user's figures/criteria.json"
echo "exit codes: every subcommand as documented"
