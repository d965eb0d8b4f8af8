#!/bin/sh
# Regenerates configs/wind_noise_tuned.yaml: GTC and Mod with and without the disturbance observer
# (disturbance_observer_radps, docs/controllers.md), continuous and on the 500 Hz flight computer,
# each tuned by `perch tune` on configs/wind_noise.yaml's perturbations and envelope (400
# evaluations on 1000 training samples per law; the observer's bandwidth tuned with the four gains
# in [2, 60] rad/s), then written into one study that `perch mc` judges on 10000 held-out samples
# (its seed is not the tuner's). docs/disturbances.md gives the table. About 25 minutes on 2 cores.
# Usage (from the source tree): sh configs/make_wind_noise_tuned.sh [PERCH_BINARY]
set -eu
perch=${1:-build/perch}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
head=$(sed -n '1,/^controllers:/p' configs/wind_noise.yaml | sed '$d')
tail=$(sed -n '/^monte_carlo:/,$p' configs/wind_noise.yaml)
observer='{min: 2, max: 60}'
for kind in plain observer; do
  {
    echo "$head"
    echo "controllers:"
    if [ "$kind" = plain ]; then
      echo "  - {name: GTC, type: gtc, flight_computer: {rate_hz: 0}}"
      echo "  - {name: Mod, type: mod, flight_computer: {rate_hz: 0}}"
      echo "  - {name: GTC-500Hz, type: gtc}"
      echo "  - {name: Mod-500Hz, type: mod}"
    else
      echo "  - {name: GTC-DOB, type: gtc, disturbance_observer_radps: 10, flight_computer: {rate_hz: 0}}"
      echo "  - {name: Mod-DOB, type: mod, disturbance_observer_radps: 10, flight_computer: {rate_hz: 0}}"
      echo "  - {name: GTC-DOB-500Hz, type: gtc, disturbance_observer_radps: 10}"
      echo "  - {name: Mod-DOB-500Hz, type: mod, disturbance_observer_radps: 10}"
    fi
    echo "$tail"
    echo "tune:"
    echo "  max_evaluations: 400"
    echo "  training_samples: 1000"
    echo "  validation_samples: 1000"
    if [ "$kind" = observer ]; then
      echo "  parameters: {position_gain_Npm: {}, velocity_gain_Nspm: {}, pitch_gain_Nmprad: {}, pitch_rate_gain_Nmsprad: {},"
      echo "               disturbance_observer_radps: $observer}"
    fi
  } >"$work/$kind.yaml"
done
"$perch" tune "$work/plain.yaml" --controller GTC --controller Mod --controller GTC-500Hz --controller Mod-500Hz \
  --out "$work/plain" --force
"$perch" tune "$work/observer.yaml" --controller GTC-DOB --controller Mod-DOB --controller GTC-DOB-500Hz \
  --controller Mod-DOB-500Hz --out "$work/observer" --force
/usr/bin/python3 - "$work" <<'PY' >configs/wind_noise_tuned.yaml
import sys, yaml
work = sys.argv[1]
plain = yaml.safe_load(open(work + "/plain/tuned.yaml"))
observer = yaml.safe_load(open(work + "/observer/tuned.yaml"))
study = plain
study["name"] = "wind_noise_tuned"
study["controllers"] = plain["controllers"] + observer["controllers"]
study["monte_carlo"]["samples"] = 10000
for key in ("tune", "cases", "cases_file", "sweep", "ablation", "gate"):
    study.pop(key, None)
print("# yaml-language-server: $schema=../docs/study.schema.json")
print("# configs/wind_noise.yaml's laws with and without the disturbance observer, each at its own tuned")
print("# gains (regenerate: sh configs/make_wind_noise_tuned.sh); perch mc configs/wind_noise_tuned.yaml")
print("# judges them on 10000 samples the tuner never saw. docs/disturbances.md has the table.")
print(yaml.safe_dump(study, sort_keys=False, width=120), end="")
PY
echo "wrote configs/wind_noise_tuned.yaml"
