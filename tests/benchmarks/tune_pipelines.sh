#!/usr/bin/env bash
# The NLopt pipelines of perch tune side by side (docs/tuning.md): each algorithm, at the same
# budget, over several tuning seeds, on configs/paper_mc.yaml's perturbations. Prints one line per
# run: controller, algorithm, seed, best training rate, held-out tuned and untuned rate, wall time.
# Usage: tune_pipelines.sh PERCH SOURCE_DIR [CONTROLLER] [EVALUATIONS] [TRAINING] [VALIDATION]
set -euo pipefail
perch=$(realpath "$1")
source_dir=$(realpath "$2")
controller=${3:-GTC}
evaluations=${4:-300}
training=${5:-1000}
validation=${6:-4000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-6s %-16s %4s %8s %8s %8s %8s\n" controller algorithm seed train held_out untuned wall_s
for algorithm in crs2+bobyqa direct_l+bobyqa isres+sbplx crs2+sbplx; do
  for seed in 1 2 3; do
    study=$work/s_${seed}.yaml
    sed 's/^name: paper_mc$/name: pipelines/' "$source_dir/configs/paper_mc.yaml" >"$study"
    printf "tune:\n  algorithm: %s\n  seed: %s\n  validation_seed: 1000\n  training_samples: %s\n  validation_samples: %s\n  max_evaluations: %s\n" \
      "$algorithm" "$seed" "$training" "$validation" "$evaluations" >>"$study"
    out=$work/out_${algorithm}_${seed}
    "$perch" tune "$study" --controller "$controller" --out "$out" --no-report --quiet
    /usr/bin/python3 - "$out/tune.json" "$controller" "$algorithm" "$seed" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
c = t["controllers"][0]
print(f"{sys.argv[2]:<6} {sys.argv[3]:<16} {sys.argv[4]:>4} {c['training']['tuned']['rate']:8.4f} "
      f"{c['validation']['tuned']['rate']:8.4f} {c['validation']['untuned']['rate']:8.4f} {c['wall_seconds']:8.1f}")
PY
  done
done
