#!/usr/bin/env bash
# perch merge against the single run (reports/files/mc_merge.h): for every shipped Monte Carlo study
# (configs/*.yaml with monte_carlo perturbations), `mc --shard 1/3, 2/3, 3/3` merged must give
# records.csv and summary.json identical byte for byte to the unsharded `mc` run; and shards whose
# studies differ are refused.
# Usage: mc_merge_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$(realpath "$1")
source_dir=$(realpath "$2")
work=$(mktemp -d /tmp/perch_merge_test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work" || fail "cd $work"

studies=0
for config in "$source_dir"/configs/*.yaml; do
  grep -q '^monte_carlo:' "$config" && grep -q '^  perturbations:' "$config" || continue
  name=$(basename "$config" .yaml)
  studies=$((studies + 1))
  "$perch" mc "$config" --samples 30 --threads 2 --no-report --quiet --out "$name/single" || fail "$name: mc"
  for k in 1 2 3; do
    "$perch" mc "$config" --samples 30 --threads 1 --shard "$k/3" --quiet --out "$name/shard$k" || fail "$name: shard $k"
  done
  "$perch" merge "$name/shard3" "$name/shard1" "$name/shard2" --out "$name/merged" --quiet || fail "$name: merge"
  for file in records.csv contacts.bin summary.json failures.csv study.resolved.yaml; do
    cmp -s "$name/single/$file" "$name/merged/$file" ||
      fail "$name: merged $file differs from the single run's: $(diff "$name/single/$file" "$name/merged/$file" | head -n 6)"
  done
done
[ "$studies" -ge 3 ] || fail "only $studies Monte Carlo studies found in $source_dir/configs"

# Shards of two different studies (same sample count) are refused by name.
"$perch" mc "$source_dir/configs/paper_mc.yaml" --samples 30 --seed 5 --shard 2/3 --quiet --out other2 || fail "mc other"
if "$perch" merge paper_mc/shard1 other2 paper_mc/shard3 --out mixed --quiet 2>err.txt; then
  fail "merge of shards of different studies succeeded"
fi
grep -q "study.resolved.yaml\|different runs" err.txt || fail "merge refusal does not name the difference: $(cat err.txt)"
echo "mc_merge_test: $studies studies merged identically"
