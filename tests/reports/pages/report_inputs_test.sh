#!/usr/bin/env bash
# `perch report` on a run folder whose summary.json or sweep.json was edited (issue 25 item 3): each
# tampered file is refused with exit 2, a message naming the file and the field, and no page written.
# The cases are classes: an empty list, a wrong type, a rate out of range, counts that do not add up,
# a grid of the wrong shape. Usage: report_inputs_test.sh PERCH_BINARY SOURCE_DIR
set -uo pipefail
perch=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

"$perch" mc "$source_dir/configs/paper_mc.yaml" --samples 12 --quiet --no-report --out "$work/mc" || exit 1
sed -E 's/points: [0-9]+/points: 9/; s/inner_samples: [0-9]+/inner_samples: 1/' \
  "$source_dir/configs/sweep_u0_z0.yaml" >"$work/sweep.yaml"
"$perch" sweep "$work/sweep.yaml" --quiet --no-report --out "$work/sweep" || exit 1

# tamper FOLDER FILE EDIT TEXT: copy FOLDER, apply the Python statement EDIT to the JSON document d
# of FILE, and expect `perch report` to exit 2 naming FILE and TEXT, with no index.html.
tamper() {
  local folder=$1 file=$2 edit=$3 text=$4
  local copy="$work/tampered"
  rm -rf "$copy" && cp -r "$work/$folder" "$copy" && rm -f "$copy/index.html"
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); $edit; json.dump(d, open(sys.argv[1], 'w'))" \
    "$copy/$file" || { fail "$edit: the edit failed"; return; }
  local err code
  err=$(timeout 120 "$perch" report "$copy" 2>&1 >/dev/null)
  code=$?
  [ "$code" -eq 2 ] || fail "$file with $edit: exit $code, expected 2: $err"
  [[ "$err" == *"$copy/$file: "*"$text"* ]] || fail "$file with $edit: expected \"$copy/$file: ...$text\" in: $err"
  [ ! -e "$copy/index.html" ] || fail "$file with $edit: index.html was written"
}

s=summary.json
tamper mc $s 'd["variants"] = []' 'field variants is an empty list'
tamper mc $s 'd["variants"][0]["success_rate"] = 1e308' 'field variants[0].success_rate = 1e+308. Expected a rate in [0, 1]'
tamper mc $s 'd["variants"][1]["success_rate"] = -0.5' 'field variants[1].success_rate = -0.5. Expected a rate in [0, 1]'
tamper mc $s 'd["variants"][0]["success_rate"] = "high"' 'field variants[0].success_rate = "high". Expected a number'
tamper mc $s 'd["variants"][0]["wilson_95"] = [0.9, 0.1]' 'field variants[0].wilson_95 = [0.9,0.1]: its lower bound exceeds its upper'
tamper mc $s 'd["variants"][0]["wilson_95"] = [0.1]' 'field variants[0].wilson_95 is not a list of two bounds'
tamper mc $s 'd["variants"][0]["successes"] = 13' 'field variants[0].successes = 13 exceeds valid_samples'
tamper mc $s 'd["variants"][0]["successes"] += 1 if d["variants"][0]["successes"] < 12 else -1' 'field variants[0].success_rate = '
tamper mc $s 'd["valid_samples"] = 11' 'fields valid_samples + invalid_samples = 11, not samples = 12'
tamper mc $s 'd["variants"][0]["valid_samples"] = 40' 'fields variants[0].valid_samples + variants[0].invalid_samples = 40'
tamper mc $s 'd["variants"][0]["criterion_failures"]["pitch"] = 99' 'field variants[0].criterion_failures.pitch = 99 exceeds 12'
tamper mc $s 'd["variants"][1]["criterion_failures"] = {}' 'field variants[1].criterion_failures names other criteria'
tamper mc $s 'd["variants"][0]["outcomes"] = []' 'field variants[0].outcomes is not an object'
tamper mc $s 'd["variants"] = {}' 'field variants is not a list'
tamper mc $s 'd["samples"] = 2**70' 'field samples = '
tamper mc $s 'd = []' 'not a perch summary: expected a JSON object'

w=sweep.json
tamper sweep $w 'd["variants"] = []' 'field variants is an empty list'
tamper sweep $w 'd["axes"] = []' 'field axes is not a list of one or two axes'
tamper sweep $w 'd["variants"][0]["success_rate"][2][3] = 1e308' 'field variants[0].success_rate[2][3] = 1e+308. Expected a rate in [0, 1]'
tamper sweep $w 'd["variants"][0]["success_rate"][0][0] = "x"' 'field variants[0].success_rate[0][0] = "x". Expected a number'
tamper sweep $w 'd["variants"][0]["success_rate"] = d["variants"][0]["success_rate"][:3]' 'field variants[0].success_rate has 3 rows, not axes[0].points = 9'
tamper sweep $w 'd["variants"][0]["most_failing"][4] = ["pitch"]' 'field variants[0].most_failing[4] is not a list of axes[1].points = 9 values'
tamper sweep $w 'd["variants"][0]["most_failing"][4][4] = 7' 'field variants[0].most_failing[4][4] = 7. Expected a text value'
tamper sweep $w 'd["nodes_evaluated"] = 1000' 'field nodes_evaluated = 1000 exceeds nodes = 81'
tamper sweep $w 'd["run_fraction_of_uniform"] = 1e308' 'field run_fraction_of_uniform = 1e+308. Expected a share in [0, 1]'
tamper sweep $w 'd["axes"][0]["points"] = "nine"' 'field axes[0].points = "nine". Expected an integer'

# Every sample invalid (issue 25 item 8): a dispersion just below the load-time rule (P(invalid plant)
# = 0.489) with 2 samples, both invalid at seed 1. The rate is null in summary.json and "no valid
# sample" in the text, and the page and the figures accept it.
printf 'controllers: [{name: GTC, type: gtc}]\nmonte_carlo:\n  samples: 2\n  seed: 1\n  perturbations:\n    mass_kg: !Uniform {min: -0.46, max: 0.0}\n' >"$work/none_valid.yaml"
text=$("$perch" mc "$work/none_valid.yaml" --no-report --out "$work/none_valid" 2>&1)
[[ "$text" == *"success 0/0 valid = no valid sample (2 invalid)"* ]] || fail "0 valid samples printed as: $text"
/usr/bin/python3 -c "import json,sys; v=json.load(open(sys.argv[1]))['variants'][0]; sys.exit(0 if v['valid_samples'] == 0 and v['success_rate'] is None else 1)" \
  "$work/none_valid/summary.json" || fail "summary.json of 0 valid samples: success_rate is not null"
timeout 300 "$perch" report "$work/none_valid" >/dev/null 2>&1 || fail "report of 0 valid samples failed"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  grep -q "^wrote .* figures" "$work/none_valid/figures/figures.log" || fail "figures of 0 valid samples failed"
fi

# The untouched folders still make their pages.
for folder in mc sweep; do
  timeout 300 "$perch" report "$work/$folder" >/dev/null 2>&1 || fail "report of the untouched $folder folder failed"
done
[ "$failures" -eq 0 ] && echo "report_inputs_test: all passed"
exit $((failures > 0))
