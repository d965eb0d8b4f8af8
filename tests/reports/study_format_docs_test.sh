#!/usr/bin/env bash
# docs/study.schema.json and docs/study-format.md are generated (`perch schema`, `perch schema
# --markdown`) and checked in: this fails when either differs from what the loader's tables give now,
# and prints the command that regenerates both.
# Usage: study_format_docs_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
"$perch" schema >"$work/study.schema.json" || { echo "FAIL: perch schema exited $?"; exit 1; }
"$perch" schema --markdown >"$work/study-format.md" || { echo "FAIL: perch schema --markdown exited $?"; exit 1; }
for name in study.schema.json study-format.md; do
  if ! diff -u "$source_dir/docs/$name" "$work/$name" >"$work/$name.diff"; then
    echo "FAIL: docs/$name is stale (it is not what perch schema prints now):"
    head -n 40 "$work/$name.diff"
    status=1
  fi
done
if [ $status -ne 0 ]; then
  echo "Regenerate both, from the source folder: build/perch schema > docs/study.schema.json && build/perch schema --markdown > docs/study-format.md"
fi
exit $status
