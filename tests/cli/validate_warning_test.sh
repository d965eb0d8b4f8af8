#!/usr/bin/env bash
# perch validate warns (stderr, exit 0) when a dispersion can leave no physical plant, with the
# probability, and when one can leave a plant that cannot hover; a study without such a dispersion
# gets no warning; one whose dispersion is non-physical everywhere is refused (exit 2).
# Usage: validate_warning_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
work=$(mktemp -d /tmp/perch_validate.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat >"$work/heavy.yaml" <<'YAML'
name: heavy
monte_carlo:
  samples: 100
  perturbations:
    mass_kg: !Gaussian {mean: 0, stddev: 0.2}
YAML
"$perch" validate "$work/heavy.yaml" >"$work/out" 2>"$work/err" || fail "validate exited $?: $(cat "$work/err")"
grep -qF "perch: warning: $work/heavy.yaml: monte_carlo.perturbations.mass_kg = Normal{mean: 0, stddev: 0.2} can leave no physical plant: P(d <= -0.235, which breaks mass_kg > 0) = 0.1200" "$work/err" \
  || fail "no P(mass <= 0) warning: $(cat "$work/err")"
grep -qF "can leave a plant that cannot hover: P(d >= 0.188, which breaks max_thrust_ratio > 1 (the rotors must be able to hover)) = 0.1736" "$work/err" \
  || fail "no cannot-hover warning: $(cat "$work/err")"
grep -q "valid. Resolved study" "$work/out" || fail "the resolved study is not printed"

"$perch" validate "$2/configs/paper_mc.yaml" >/dev/null 2>"$work/err" || fail "paper_mc: exit $?"
[ ! -s "$work/err" ] || fail "a warning for paper_mc, which disperses no plant parameter: $(cat "$work/err")"

sed 's/!Gaussian {mean: 0, stddev: 0.2}/!Uniform {min: -0.5, max: -0.3}/' "$work/heavy.yaml" >"$work/hollow.yaml"
"$perch" validate "$work/hollow.yaml" >/dev/null 2>"$work/err"
rc=$?
[ $rc -eq 2 ] || fail "a dispersion non-physical everywhere: exit $rc, expected 2"
grep -q "every value leaves no physical plant" "$work/err" || fail "refusal does not say why: $(cat "$work/err")"
# Unit slips (issue 26, item 5): grams typed as kg loads, with the implausible quantities named
# (exit 0); degrees typed as radians in the pitch tolerance is refused (exit 2).
printf 'name: grams\nvehicle:\n  mass_kg: 235\n' >"$work/grams.yaml"
"$perch" validate "$work/grams.yaml" >/dev/null 2>"$work/err" || fail "mass_kg: 235 exited $?: $(cat "$work/err")"
grep -qF "perch: warning: $work/grams.yaml: radius of gyration sqrt(inertia_kgm2 / mass_kg) = " "$work/err" \
  || fail "no radius-of-gyration warning: $(cat "$work/err")"
grep -qF "the plan's manoeuvre time T_est = 12.7 ms (beta_max = 2 F_max L / I = 77885 rad/s^2)" "$work/err" \
  || fail "no manoeuvre-time warning: $(cat "$work/err")"
printf 'name: degrees\nsuccess:\n  pitch_tolerance_rad: 6\n' >"$work/degrees.yaml"
"$perch" validate "$work/degrees.yaml" >/dev/null 2>"$work/err"
rc=$?
[ $rc -eq 2 ] || fail "pitch_tolerance_rad: 6: exit $rc, expected 2"
grep -qF "success.pitch_tolerance_rad = 6. Violated constraint: 0 < pitch_tolerance_rad < pi/2" "$work/err" \
  || fail "the refusal does not say why: $(cat "$work/err")"
echo "validate warnings: ok"
