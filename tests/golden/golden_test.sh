#!/usr/bin/env bash
# Golden outputs: every shipped config through every subcommand that applies to it, at a small size,
# and the SHA-256 of every file written (run_info.json aside: it holds timing and the machine; so are
# the bookkeeping files .perch-lock and .perch-files of reports/files/output_folder.h) and of
# what each command prints on stdout, compared with tests/golden/hashes.sha256. It guards byte identity
# through refactoring. A change that alters outputs on purpose regenerates the hashes in the same
# commit (`golden_test.sh PERCH SOURCE_DIR --update`) and says why in its message.
# Usage: golden_test.sh PERCH_BINARY SOURCE_DIR [--update]
set -uo pipefail
perch=$(realpath "$1")
source_dir=$(realpath "$2")
update=${3:-}
stored=$source_dir/tests/golden/hashes.sha256
work=$(mktemp -d /tmp/perch_golden.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Relative paths only, so that no output names this machine's folders.
cp -r "$source_dir/configs" "$work/configs"
cd "$work" || fail "cd $work"
mkdir -p out stdout

# run NAME ARGS...: perch ARGS with stdout kept as stdout/NAME.txt; a non-zero exit fails the test.
run() {
  local name=$1
  shift
  "$perch" "$@" >"stdout/$name.txt" 2>"stdout/$name.err" || fail "perch $* (exit $?): $(tail -n 5 "stdout/$name.err")"
  rm -f "stdout/$name.err"
}

# refused NAME CODE ARGS...: perch ARGS must exit with CODE; its stderr is kept as stdout/NAME.err.
refused() {
  local name=$1 code=$2
  shift 2
  "$perch" "$@" >"stdout/$name.txt" 2>"stdout/$name.err"
  local got=$?
  [ $got -eq "$code" ] || fail "perch $* exited $got, expected $code"
}

# The sweep configs at a small size: 9 x 9 points (8 + 1, as refinement_levels 3 needs), 4 inner samples.
small_sweep() {
  sed -E 's/points: [0-9]+/points: 9/; s/inner_samples: [0-9]+/inner_samples: 4/' "$1" >"$2"
}

for config in configs/*.yaml; do
  name=$(basename "$config" .yaml)
  run "$name.validate" validate "$config"
  has_mc=$(grep -c '^monte_carlo:' "$config")
  has_cases=$(grep -c '^cases:' "$config")
  has_sweep=$(grep -c '^sweep:' "$config")
  if [ "$has_mc" -gt 0 ] && grep -q '^  perturbations:' "$config"; then
    run "$name.mc" mc "$config" --samples 64 --threads 2 --no-report --out "out/$name/mc"
    run "$name.shard1" mc "$config" --samples 64 --threads 1 --shard 1/2 --quiet --out "out/$name/shard1"
    run "$name.shard2" mc "$config" --samples 64 --threads 2 --shard 2/2 --quiet --out "out/$name/shard2"
    run "$name.merge" merge "out/$name/shard2" "out/$name/shard1" --out "out/$name/merged"
    if [ "$has_sweep" -gt 0 ]; then  # a sweep numbers its runs by grid point: the STUDY form is refused
      refused "$name.replay" 2 replay "$config" --sample 5 --out "out/$name/replay/replay.csv"
    else
      run "$name.replay" replay "$config" --sample 5 --out "out/$name/replay/replay.csv"
    fi
    run "$name.replay_folder" replay "out/$name/merged" --sample 5 --out "out/$name/replay_folder/replay.csv" \
      --records "out/$name/replay_folder/records.csv"
    if grep -q 'rate_hz: *[1-9]' "$config"; then  # a discrete flight computer: refused by name
      refused "$name.sensitivity" 3 sensitivity "$config" --mc-samples 64 --threads 2 --out "out/$name/sensitivity"
    else
      run "$name.sensitivity" sensitivity "$config" --mc-samples 64 --threads 2 --out "out/$name/sensitivity"
    fi
  fi
  if [ "$has_cases" -gt 0 ]; then
    run "$name.cases" cases "$config" --out "out/$name/cases"
    run "$name.mc_cases" mc "$config" --threads 2 --no-report --out "out/$name/mc_cases" --quiet
    first_case=$(sed -n -E '/^cases:/,$ s/^  - name: *([^ #]+).*/\1/p' "$config" | head -n 1)
    run "$name.simulate" simulate "$config" --case "$first_case" --out "out/$name/simulate/$first_case.csv"
  else
    run "$name.simulate" simulate "$config" --out "out/$name/simulate/nominal.csv"
  fi
  if [ "$has_sweep" -gt 0 ]; then
    small_sweep "$config" "configs/${name}_small.yaml.tmp"
    mv "configs/${name}_small.yaml.tmp" "out/${name}_small.yaml"
    run "$name.sweep" sweep "out/${name}_small.yaml" --threads 2 --no-report --out "out/$name/sweep"
    run "$name.sweep_adaptive" sweep "out/${name}_small.yaml" --adaptive --threads 2 --no-report \
      --out "out/$name/sweep_adaptive"
  fi
done
run gate.gate gate configs/gate.yaml --baseline configs/baselines/gate.json --threads 2 --report out/gate/verdict.json
run rare_mod.rare rare configs/rare_mod.yaml --controller LQR --samples 200 --check-samples 200 --threads 2 \
  --out out/rare_mod/rare
run rare_mod.rare_height rare configs/rare_mod.yaml --controller LQR --criterion height --samples 200 --threads 2
run rare_mod.rare_replay replay out/rare_mod/rare --sample 7 --out out/rare_mod/rare_replay/replay.csv
run paper_mc.ablate ablate configs/paper_mc.yaml --controller Mod --samples 64 --threads 2 --out out/paper_mc/ablate
run paper_mc.ablate_factorial ablate configs/paper_mc.yaml --controller GTC --factorial --samples 32 --threads 2 \
  --no-report --out out/paper_mc/ablate_factorial

find out stdout -type f ! -name run_info.json ! -name .perch-lock ! -name .perch-files -print0 | LC_ALL=C sort -z | xargs -0 sha256sum >hashes.sha256
if [ "$update" = "--update" ]; then
  cp hashes.sha256 "$stored"
  echo "golden: stored $(wc -l <hashes.sha256) hashes in $stored"
  exit 0
fi
[ -f "$stored" ] || fail "no stored hashes ($stored); run with --update"
if ! diff <(awk '{ print $2, $1 }' "$stored") <(awk '{ print $2, $1 }' hashes.sha256) >diff.txt; then
  echo "golden outputs differ from $stored (< stored, > now):" >&2
  cat diff.txt >&2
  exit 1
fi
echo "golden: $(wc -l <hashes.sha256) files identical to the stored hashes"
