#!/bin/sh
# Regenerates configs/paper_mc_tuned.yaml: GTC, Mod, LQR and LQR-x of configs/paper_mc.yaml, each
# tuned by `perch tune` with the default tune section (2000 training samples, seed 16; 1500
# evaluations; held out: 10000 samples, seed 17), written into one study. docs/tuning.md and
# docs/reproduction.md give the results. The tune folder (tune.json, the report) is kept in
# perch-out/paper_mc/tune.
# Usage (from the source tree): sh configs/make_tuned.sh [PERCH_BINARY]
set -eu
perch=${1:-build/perch}
"$perch" tune configs/paper_mc.yaml --controller GTC --controller Mod --controller LQR --controller LQR-x \
  --out perch-out/paper_mc/tune --force
cp perch-out/paper_mc/tune/tuned.yaml configs/paper_mc_tuned.yaml
echo "wrote configs/paper_mc_tuned.yaml"
