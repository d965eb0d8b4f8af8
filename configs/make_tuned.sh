#!/bin/sh
# Regenerates configs/paper_mc_tuned.yaml: GTC, Mod, LQR and LQR-x of configs/paper_mc.yaml, each
# tuned by `perch tune` on the study's perturbations and envelope and written into one study. The
# tune section is the default one (docs/tuning.md) but for a smaller budget, 400 evaluations on
# 1000 training samples per law (the defaults are 1500 on 2000), so that the four laws tune in
# minutes on a shared 2-core machine; held out: 10000 samples, seed 17. docs/tuning.md and
# docs/reproduction.md give the results; the tune folder (tune.json, the report) is kept in
# perch-out/paper_mc/tune.
# Usage (from the source tree): sh configs/make_tuned.sh [PERCH_BINARY]
set -eu
perch=${1:-build/perch}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp configs/paper_mc.yaml "$work/paper_mc.yaml"
printf '\ntune:\n  max_evaluations: 400\n  training_samples: 1000\n' >>"$work/paper_mc.yaml"
"$perch" tune "$work/paper_mc.yaml" --controller GTC --controller Mod --controller LQR --controller LQR-x \
  --out perch-out/paper_mc/tune --force
# The shipped copy names the study schema for editors (docs/study-format.md), says how to regenerate
# it and leaves out the resolved form's empty cases list.
{ echo '# yaml-language-server: $schema=../docs/study.schema.json'; sed -e "1s|perch mc tuned.yaml|perch mc configs/paper_mc_tuned.yaml (regenerate: sh configs/make_tuned.sh)|" \
  -e '/^cases:$/{N;/\n  \[\]$/d;}' -e '/^cases_file: ""$/d' perch-out/paper_mc/tune/tuned.yaml; } >configs/paper_mc_tuned.yaml
echo "wrote configs/paper_mc_tuned.yaml"
