#!/usr/bin/env bash
# mpirun -np 2 perch mc must write records.csv and summary.json identical byte for byte to the
# threaded single-process run, and --shard K/N + perch merge must too. With CONFIG and SAMPLES (a
# study whose controllers have memory: tests/configs/stateful/stateful_mc.yaml), --threads 1 must
# equal --threads 2 as well, and with STATE_COLUMNS the records' header must end in that many
# controller_<state> columns (so the test checks the rows that carry them).
# Usage: mpi_test.sh PERCH_BINARY SOURCE_DIR [CONFIG SAMPLES [STATE_COLUMNS]]
set -uo pipefail
perch=$1
config=${3:-$2/configs/paper_mc.yaml}
work=$(mktemp -d /tmp/perch_mpi.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
samples=${4:-3000}  # 3 blocks of 1024: rank 0 runs blocks 0 and 2 (partial), rank 1 block 1

"$perch" mc "$config" --samples $samples --out "$work/threads" --quiet --no-report --threads 2 || fail "threaded run"
state_columns=$(head -n 1 "$work/threads/records.csv" | tr ',' '\n' | grep -c '^controller_')
echo "records.csv: $state_columns controller state columns"
[ -z "${5:-}" ] || [ "$state_columns" -eq "$5" ] || fail "$state_columns controller state columns, expected $5"
if [ $# -ge 4 ]; then
  "$perch" mc "$config" --samples $samples --out "$work/thread1" --quiet --no-report --threads 1 || fail "1-thread run"
  for f in records.csv contacts.bin summary.json failures.csv records.chunks; do
    cmp "$work/threads/$f" "$work/thread1/$f" || fail "$f differs between --threads 1 and --threads 2"
  done
  echo "--threads 1 and 2: identical"
fi

# What mpirun needs in a root container: --allow-run-as-root; --oversubscribe for more ranks than
# cores; the shared-memory transport only (no network probing).
flags=(-np 2 --oversubscribe --mca btl self,vader)
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
if command -v mpirun >/dev/null; then
  mpirun "${flags[@]}" "$perch" mc "$config" --samples $samples --out "$work/mpi" --quiet --no-report || fail "mpirun run"
  for f in records.csv contacts.bin summary.json failures.csv study.resolved.yaml records.chunks; do
    cmp "$work/threads/$f" "$work/mpi/$f" || fail "$f differs between mpirun -np 2 and the threaded run"
  done
  grep -q '"ranks": 2' "$work/mpi/run_info.json" || fail "run_info.json does not show 2 ranks"
  echo "mpirun -np 2: identical"
else
  fail "mpirun not found (openmpi-bin)"
fi

for k in 1 2 3; do
  "$perch" mc "$config" --samples $samples --shard $k/3 --out "$work/shard$k" --quiet --no-report || fail "shard $k"
done
"$perch" merge "$work/shard2" "$work/shard3" "$work/shard1" --out "$work/merged" --quiet || fail "merge"
for f in records.csv contacts.bin summary.json failures.csv study.resolved.yaml; do
  cmp "$work/threads/$f" "$work/merged/$f" || fail "$f differs between the merged shards and the threaded run"
done
echo "--shard 1..3/3 + merge: identical"
echo PASS
