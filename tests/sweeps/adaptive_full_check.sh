#!/usr/bin/env bash
# Opt-in full-size check (`cmake --build BUILD --target sweep_adaptive_check`): each shipped sweep
# config run uniform and --adaptive; the 50 % boundary and every point's side of it must agree, and
# the runs used are printed beside the uniform grid's.
set -euo pipefail
perch="$1"; source_dir="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for config in sweep_u0_z0 sweep_u0_w0; do
  "$perch" sweep "$source_dir/configs/$config.yaml" --out "$out/$config-uniform" --no-report --quiet
  "$perch" sweep "$source_dir/configs/$config.yaml" --adaptive --out "$out/$config-adaptive" --no-report --quiet
  /usr/bin/python3 - "$out/$config-uniform/sweep.json" "$out/$config-adaptive/sweep.json" "$config" <<'PY'
import json, sys
u, a = (json.load(open(p)) for p in sys.argv[1:3])
bad = 0
for vu, va in zip(u["variants"], a["variants"]):
    side = lambda v: [[r >= 0.5 for r in row] for row in v["success_rate"]]
    same = side(vu) == side(va) and vu["contour_50"] == va["contour_50"]
    bad += not same
    print(f"{sys.argv[3]} {vu['name']}: boundary {'identical' if same else 'DIFFERENT'}")
print(f"{sys.argv[3]}: adaptive {a['runs']} runs vs uniform {u['uniform_runs']} ({100 * a['run_fraction_of_uniform']:.1f} %)")
sys.exit(1 if bad else 0)
PY
done
