#!/usr/bin/env bash
# CI stage: the statistical regression gate (docs/gate.md). Runs configs/gate.yaml (2000 samples
# through the shipped GTC and Mod) and compares it with configs/baselines/gate.json; a regression
# fails the stage (exit 1) with its table, a missing, corrupted or mismatched baseline too (exit 2).
# The verdict table is also written as JSON for the job's artifacts.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=${PERCH_BUILD_DIR:-build}
if [[ ! -x "$build_dir/perch" ]]; then
  bash setup.sh build   # the test stage normally built it already
fi
start_ns=$(date +%s%N)
status=0
"$build_dir/perch" gate configs/gate.yaml --baseline configs/baselines/gate.json \
  --report "$build_dir/gate-report.json" || status=$?
echo "gate: $(( ($(date +%s%N) - start_ns) / 1000000 )) ms, exit $status, verdict table in $build_dir/gate-report.json"
exit "$status"
