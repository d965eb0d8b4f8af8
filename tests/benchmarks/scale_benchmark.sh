#!/usr/bin/env bash
# Issue 15's scale runs (targets 4 and 6): tests/configs/scale/paper_mc_gtc_mod.yaml (paper_mc with
# GTC and Mod) at 10^6 and 10^7 samples, --no-report, all cores; prints wall time, max RSS (from
# run_info.json, getrusage) and the size of each output file. Opt-in, never in CTest: the 10^7 run
# takes about 10 minutes on 2 cores and writes about 8 GB (records.csv 7.3 GB, contacts.bin 1.1 GB).
# Usage: tests/benchmarks/scale_benchmark.sh [PERCH_BINARY] [SAMPLES...]   (default: build/perch 1000000 10000000)
#        cmake --build build --target benchmark_scale
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
perch=${1:-$here/build/perch}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000000 10000000)
work=$(mktemp -d "${TMPDIR:-/tmp}/perch_scale.XXXXXX")
trap 'rm -rf "$work"' EXIT
echo "load before: $(uptime)"
for n in "${sizes[@]}"; do
  out="$work/n$n"
  start=$(date +%s.%N)
  "$perch" mc "$here/tests/configs/scale/paper_mc_gtc_mod.yaml" --samples "$n" --out "$out" --quiet --no-report
  end=$(date +%s.%N)
  /usr/bin/python3 - "$out" "$n" "$start" "$end" <<'PY'
import json, os, sys
out, n, start, end = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
info = json.load(open(os.path.join(out, "run_info.json")))
mib = 1 << 20
print(f"{n} samples x GTC+Mod: wall {end - start:.1f} s (run {info['wall_seconds']:.1f} s, {info['threads']} threads, "
      f"{info['runs_per_second']:.0f} runs/s), max RSS {info['max_rss_bytes'] / mib:.1f} MiB")
for name in ("records.csv", "contacts.bin", "failures.csv", "summary.json"):
    size = os.path.getsize(os.path.join(out, name))
    shown = f"{size / mib:.1f} MiB" if size >= mib else f"{size} B"
    print(f"  {name}: {shown} ({size / n:.1f} B per sample)")
PY
  rm -rf "$out"
done
echo "load after: $(uptime)"
