#!/usr/bin/env bash
# perch mc under kill -9 at several points, resumed to completion, must end with the files of an
# uninterrupted run; a resume with a changed study is refused naming the difference; a full disk
# (a 64 KiB tmpfs, when this machine lets us mount one) gives a clear error and an intact checkpoint.
# FORMAT (default csv) is the --records format: csv.zst checks the same with one zstd frame per chunk,
# where a kill leaves a torn frame.
# CONFIG and SAMPLES replace the default study and its 8000 samples (a study whose controllers have
# memory: tests/configs/stateful/stateful_mc.yaml, whose records end in controller_<state> columns).
# Usage: mc_interrupt_test.sh PERCH_BINARY SOURCE_DIR [FORMAT [CONFIG SAMPLES]]
set -uo pipefail
perch=$1
config=${4:-$2/configs/paper_mc.yaml}
format=${3:-csv}
records=records.csv
[ "$format" = csv.zst ] && records=records.csv.zst
work=$(mktemp -d /tmp/perch_interrupt.XXXXXX)
trap 'mountpoint -q "$work/full" 2>/dev/null && umount "$work/full"; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
samples=${5:-8000}

"$perch" mc "$config" --samples $samples --out "$work/reference" --quiet --no-report --threads 2 --records "$format" ||
  fail "reference run"

# Kill the run as soon as records.chunks names at least N chunks (N = 0: at once), at growing N, and
# resume each time; each kill lands wherever the run happens to be (inside a chunk, between files).
chunks_done() {
  local n
  n=$(grep -c '^chunk ' "$work/killed/records.chunks" 2>/dev/null)
  echo "${n:-0}"
}
for n in 0 1 3 5; do
  "$perch" mc "$config" --samples $samples --out "$work/killed" --quiet --no-report --threads 2 --resume \
    --records "$format" &
  pid=$!
  for _ in $(seq 1 3000); do
    [ "$(chunks_done)" -ge $n ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.01
  done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
done
last=$(tail -n 1 "$work/killed/records.chunks" 2>/dev/null | awk '$1 == "chunk" { print $2 + $3 }')
echo "after the kills: ${last:-0} of $samples samples in intact chunks"
[ "${last:-0}" -lt $samples ] || fail "the kills came too late to test anything"
# A torn tail on top: bytes past the last named chunk (half a row, or the start of a zstd frame)
# must be cut off and redone.
if [ -f "$work/killed/$records" ]; then
  if [ "$format" = csv.zst ]; then
    printf '123,GTC,0.1\n' | zstd -q -c | head -c 9 >>"$work/killed/$records"
  else
    printf '123,GTC,0.1' >>"$work/killed/$records"
  fi
fi
out=$("$perch" mc "$config" --samples $samples --out "$work/killed" --threads 2 --resume --no-report --records "$format" 2>&1) ||
  fail "final resume: $out"
grep "resumed at sample" <<<"$out" || echo "(the last kill came before the first chunk: a fresh start)"
for f in $records records.schema.json contacts.bin summary.json failures.csv study.resolved.yaml; do
  cmp "$work/reference/$f" "$work/killed/$f" || fail "$f differs after kill -9 and resume"
done
echo "kill -9 and resume: identical $records, records.schema.json, contacts.bin, summary.json, failures.csv, study.resolved.yaml"
if [ "$format" = csv.zst ]; then
  zstd -q -t "$work/killed/$records" || fail "$records is not a valid zstd stream after the resume"
fi

# A changed study is refused, naming the key.
msg=$("$perch" mc "$config" --samples $samples --seed 99 --out "$work/killed" --quiet --no-report --resume \
  --records "$format" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "resume with a changed seed: exit $rc, expected 2"
grep -q "monte_carlo.seed" <<<"$msg" || fail "resume refusal does not name monte_carlo.seed: $msg"

# No --resume or --force on a non-empty folder.
msg=$("$perch" mc "$config" --samples $samples --out "$work/killed" --quiet --no-report 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "non-empty folder: exit $rc, expected 2"
grep -q -- "--resume" <<<"$msg" || fail "non-empty folder message does not say what to do: $msg"

# A full disk.
mkdir -p "$work/full"
if mount -t tmpfs -o size=64k tmpfs "$work/full" 2>/dev/null; then
  msg=$("$perch" mc "$config" --samples $samples --out "$work/full/run" --quiet --no-report 2>&1)
  rc=$?
  [ $rc -eq 3 ] || fail "full disk: exit $rc, expected 3 ($msg)"
  grep -q "No space left on device" <<<"$msg" || fail "full disk message: $msg"
  [ ! -e "$work/full/run/summary.json" ] || fail "full disk left a summary.json"
  echo "full disk: $msg"
  umount "$work/full"
else
  echo "full disk: cannot mount a tmpfs here, not checked"
fi
echo PASS
