#!/usr/bin/env bash
# The messages of perch merge and perch mc --resume name what is wrong (issue 25 item 12): shards of
# different seeds or sample counts name the study key; a full disk while merging is the output's
# failure (exit 3), not a damaged shard; a merged folder refuses --resume as a merge; --until-halfwidth,
# --max-samples and --records changed on --resume are named as those options, with both values.
# Usage: run_messages_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$(realpath "$1")
source_dir=$(realpath "$2")
config="$source_dir/configs/paper_mc.yaml"
work=$(mktemp -d /tmp/perch_messages_test.XXXXXX)
trap 'mountpoint -q "$work/full" 2>/dev/null && umount "$work/full"; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work" || fail "cd $work"

# expect CODE TEXT... -- COMMAND: the command exits CODE and its stderr holds every TEXT.
expect() {
  local code=$1; shift
  local texts=()
  while [ "$1" != "--" ]; do texts+=("$1"); shift; done
  shift
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq "$code" ] || fail "$*: exit $rc, expected $code ($err)"
  for text in "${texts[@]}"; do
    grep -qF -- "$text" <<<"$err" || fail "$*: \"$text\" not in: $err"
  done
  echo "ok: $err"
}

mc() { "$perch" mc "$config" --quiet --no-report "$@"; }

mc --samples 30 --shard 1/2 --out s1 || fail "shard 1/2"
mc --samples 30 --shard 2/2 --out s2 || fail "shard 2/2"
mc --samples 30 --shard 2/2 --seed 5 --out seed5 || fail "shard 2/2 --seed 5"
mc --samples 40 --shard 2/2 --out samples40 || fail "shard 2/2 --samples 40"

# Shards of another seed or sample count: the key and both values, not two config hashes.
expect 2 "different runs" "monte_carlo.seed: " "(s1) vs 5 (seed5)" -- "$perch" merge s1 seed5 --out m_seed
expect 2 "monte_carlo.samples: 30 (s1) vs 40 (samples40)" -- "$perch" merge s1 samples40 --out m_samples

# A merged folder is a merge: --resume says so (not "started with block = (none)").
"$perch" merge s1 s2 --out merged --quiet || fail "merge"
expect 2 "merged is the merge of 2 shards (perch merge)" "Resume the shards" -- mc --samples 30 --resume --out merged

# Options changed on --resume are named as the options, with both values.
mc --samples 300 --records csv.zst --out zst || fail "mc --records csv.zst"
expect 2 "started with --records csv.zst, this run has --records csv" -- mc --samples 300 --resume --out zst
mc --samples 300 --out plain || fail "mc"
expect 2 "started with no --until-halfwidth, this run has --until-halfwidth 0.05" -- \
  mc --samples 300 --resume --until-halfwidth 0.05 --out plain
mc --until-halfwidth 0.2 --max-samples 2000 --out capped; rc=$?
[ $rc -eq 0 ] || [ $rc -eq 4 ] || fail "mc --until-halfwidth: exit $rc"
expect 2 "started with --max-samples 2000, this run has --max-samples 3000" -- \
  mc --until-halfwidth 0.2 --max-samples 3000 --resume --out capped
expect 2 "started with --until-halfwidth 0.2, this run has no --until-halfwidth" -- mc --resume --out capped

# A full disk while merging: the output's I/O failure (exit 3, the file and the OS reason), the
# shards intact; never "damaged or unfinished ... rerun that shard with --resume".
mc --samples 2000 --shard 1/2 --out big1 || fail "big shard 1/2"
mc --samples 2000 --shard 2/2 --out big2 || fail "big shard 2/2"
mkdir -p full
if mount -t tmpfs -o size=1000k tmpfs full 2>/dev/null; then
  msg=$(expect 3 "writing the merged folder full/m failed: full/m/" "No space left on device" "The shards are intact" \
    -- "$perch" merge big1 big2 --out full/m) || exit 1
  echo "$msg"
  ! grep -q "damaged\|--resume" <<<"$msg" || fail "full disk blamed on a shard or told to --resume: $msg"
  umount full
else
  echo "full disk: cannot mount a tmpfs here, not checked"
fi
echo "run_messages_test: passed"
