#!/usr/bin/env bash
# Memory independent of N (issue 15, target 4): perch mc at 200k samples may not use more than 8 MiB
# of resident memory beyond what it uses at 20k (the max RSS run_info.json reports from getrusage),
# and summary.json may not grow with N beyond the digits of its counts (no per-sample content: the
# failing samples are in failures.csv). One controller and --no-report keep it cheap.
# Usage: mc_memory_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
config=$2/tests/configs/scale/paper_mc_gtc.yaml
work=$(mktemp -d "${TMPDIR:-/tmp}/perch_memory.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for n in 20000 200000; do
  "$perch" mc "$config" --samples $n --out "$work/n$n" --quiet --no-report --threads 2 || fail "perch mc --samples $n"
done
/usr/bin/python3 - "$work" <<'PY' || exit 1
import json, os, sys
work = sys.argv[1]
info = {n: json.load(open(f"{work}/n{n}/run_info.json")) for n in (20000, 200000)}
for n, i in info.items():
    if not isinstance(i.get("max_rss_bytes"), int):
        sys.exit(f"FAIL: {work}/n{n}/run_info.json: no integer max_rss_bytes (the max RSS from getrusage)")
small, large = info[20000]["max_rss_bytes"], info[200000]["max_rss_bytes"]
mib = 1 << 20
print(f"max RSS: {small / mib:.1f} MiB at 20k samples, {large / mib:.1f} MiB at 200k")
if large - small > 8 * mib:
    sys.exit(f"FAIL: max RSS grows by {(large - small) / mib:.1f} MiB from 20k to 200k samples (limit 8 MiB)")
sizes = {n: os.path.getsize(f"{work}/n{n}/summary.json") for n in (20000, 200000)}
print(f"summary.json: {sizes[20000]} bytes at 20k samples, {sizes[200000]} at 200k")
# A count gains one digit per tenfold N; a few dozen counts in all.
if sizes[200000] - sizes[20000] > 200:
    sys.exit(f"FAIL: summary.json grows by {sizes[200000] - sizes[20000]} bytes from 20k to 200k samples")
PY
echo "PASS"
