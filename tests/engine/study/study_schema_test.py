#!/usr/bin/env python3
"""The schema of `perch schema` against the loader (issue 17, section 1): a study loaded with Debian's
python3-yaml (a loader with constructors for perch's tags, building their JSON form {"!Uniform": {...}})
and checked with python3-jsonschema (draft 2020-12).

- every shipped config, and the resolved study perch writes for it (every key, defaults included),
  is valid under the schema;
- every hostile config (tests/configs/hostile, all refused by perch) is refused by the validator too,
  unless it breaks a rule the schema cannot state: those are listed below with the rule, and each rule
  must be one the schema lists as perch's own (x-perch-loader-only-rules, docs/study-format.md);
- the JSON form of the tags: a tagged map validates, a tag on a number or an unknown tag does not.

Usage: study_schema_test.py PERCH SOURCE_DIR
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import jsonschema
import yaml

# Hostile configs the schema accepts, with the loader-only rule each breaks (its id in the schema).
LOADER_ONLY = {
    "pitch0_in_degrees.yaml": "plausible",
    "pitch0_gaussian_too_wide.yaml": "plausible",
    "case_pitch0_in_degrees.yaml": "plausible",
    "sweep_axis_pitch0_in_degrees.yaml": "plausible",
    "case_cannot_hover.yaml": "plant",
    "case_name_c1_control.yaml": "names",
    "cases_file_invalid_utf8.yaml": "files",
    "mass_mostly_nonphysical.yaml": "plant",
    "case_name_with_comma.yaml": "names",
    "case_name_with_nul_escape.yaml": "names",
    "case_name_with_path.yaml": "names",
    "case_nonphysical_plant.yaml": "plant",
    "cases_file_bad_name.yaml": "files",
    "cases_file_cannot_hover.yaml": "files",
    "cases_file_duplicate_column.yaml": "files",
    "cases_file_empty_name.yaml": "files",
    "cases_file_is_folder.yaml": "files",
    "controller_name_with_comma.yaml": "names",
    "duplicate_controller.yaml": "names",
    "duplicate_key.yaml": "yaml",
    "flight_computer_delay_without_rate.yaml": "plan",
    "lhs_out_of_memory.yaml": "samples",
    "lhs_too_many.yaml": "samples",
    "long_study_name.yaml": "names",
    "mass_nonphysical_everywhere.yaml": "plant",
    "missing_cases_file.yaml": "files",
    "name_with_path.yaml": "names",
    "nan_inertia.yaml": "yaml",
    "relative_on_initial_state.yaml": "relative",
    "relative_zero_nominal.yaml": "relative",
    "relative_mass_nonphysical_everywhere.yaml": "plant",
    "seed_beyond_uint64.yaml": "yaml",
    "start_below_floor.yaml": "plan",
    "sweep_axis_cannot_hover.yaml": "plant",
    "sweep_axis_nonphysical.yaml": "plant",
    "thrust_ratio_cannot_hover_everywhere.yaml": "plant",
    "thrust_ratio_invalid_by_two_regions.yaml": "plant",
    "tiny_trace_interval.yaml": "plan",
    "truncated_no_mass.yaml": "distribution",
    "uniform_inverted.yaml": "distribution",
    "untagged_distribution_map.yaml": "tags",
    "wind_without_drag.yaml": "wind",
    "ablation_unknown_controller.yaml": "ablation",
    "sweep_controller_axis_negative_gain.yaml": "sweep",
    "sweep_controller_axis_unknown_option.yaml": "sweep",
    "tune_same_seeds.yaml": "tune",
}


class StudyLoader(yaml.SafeLoader):
    """YAML as perch reads it: YAML 1.2 core booleans and numbers (1e8 is a number, yes is text), and a
    local tag !T on a node as the one-key map {"!T": value}, the schema's JSON form of a tag."""


StudyLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers
            if tag not in ("tag:yaml.org,2002:bool", "tag:yaml.org,2002:float", "tag:yaml.org,2002:int")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
StudyLoader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                                  list("tTfF"))
StudyLoader.add_implicit_resolver("tag:yaml.org,2002:int", re.compile(r"^[-+]?[0-9]+$"), list("-+0123456789"))
StudyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def _tagged(loader, suffix, node):
    if isinstance(node, yaml.MappingNode):
        value = loader.construct_mapping(node, deep=True)
    elif isinstance(node, yaml.SequenceNode):
        value = loader.construct_sequence(node, deep=True)
    else:
        value = loader.construct_scalar(node)
    return {"!" + suffix: value}


StudyLoader.add_multi_constructor("!", _tagged)


def load(text):
    return yaml.load(text, Loader=StudyLoader)


def errors_of(validator, document):
    return sorted(validator.iter_errors(document), key=lambda e: list(e.path))


def main():
    perch, source = sys.argv[1], sys.argv[2]
    failures = []
    schema = json.loads(subprocess.run([perch, "schema"], check=True, capture_output=True, text=True).stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    rule_ids = {rule["id"] for rule in schema["x-perch-loader-only-rules"]}

    # Every shipped study, as written and as perch resolves it.
    shipped = sorted(glob.glob(os.path.join(source, "configs", "*.yaml")) +
                     glob.glob(os.path.join(source, "tests", "configs", "scale", "*.yaml")))
    for path in shipped:
        name = os.path.relpath(path, source)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if name.startswith("configs") and not text.startswith("# yaml-language-server: $schema=../docs/study.schema.json\n"):
            failures.append(f"{name}: the first line is not # yaml-language-server: $schema=../docs/study.schema.json")
        for e in errors_of(validator, load(text)):
            failures.append(f"{name}: the schema refuses a shipped config: {list(e.path)}: {e.message}")
        run = subprocess.run([perch, "validate", path], capture_output=True, text=True)
        if run.returncode != 0:
            failures.append(f"{name}: perch validate exited {run.returncode}: {run.stderr.strip()}")
            continue
        resolved = load(run.stdout)  # the comment lines aside, the resolved study
        for e in errors_of(validator, resolved):
            failures.append(f"{name}: the schema refuses its resolved study: {list(e.path)}: {e.message}")

    # The hostile corpus: refused by both, or by perch alone for a listed loader-only rule.
    hostile = sorted(glob.glob(os.path.join(source, "tests", "configs", "hostile", "*.yaml")))
    for path in hostile:
        name = os.path.basename(path)
        run = subprocess.run([perch, "validate", path], capture_output=True, text=True)
        if run.returncode != 2:
            failures.append(f"hostile {name}: perch validate exited {run.returncode}, expected 2")
        try:
            with open(path, encoding="utf-8") as f:
                document = load(f.read())
            refused = bool(errors_of(validator, document))
        except (yaml.YAMLError, UnicodeDecodeError, ValueError, RecursionError):
            refused = True  # not YAML the loader takes: refused before the schema
        if name in LOADER_ONLY:
            if LOADER_ONLY[name] not in rule_ids:
                failures.append(f"hostile {name}: rule {LOADER_ONLY[name]} is not in x-perch-loader-only-rules")
            if refused:
                failures.append(f"hostile {name}: listed as loader-only ({LOADER_ONLY[name]}), but the schema "
                                f"refuses it: remove it from LOADER_ONLY")
        elif not refused:
            failures.append(f"hostile {name}: perch refuses it, the schema accepts it (a structural rule the "
                            f"schema misses, or a loader-only rule to list in LOADER_ONLY)")
    for name in LOADER_ONLY:
        if not os.path.exists(os.path.join(source, "tests", "configs", "hostile", name)):
            failures.append(f"LOADER_ONLY names {name}, which is not in tests/configs/hostile")

    # The JSON form of the tags.
    forms = {
        "monte_carlo: {perturbations: {u0_mps: !Uniform {min: -0.3, max: 0.3}}}": True,
        "monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0.05, scale: relative}}}": True,
        "monte_carlo: {perturbations: {u0_mps: {distribution: uniform, min: -0.3, max: 0.3}}}": True,
        "monte_carlo: {perturbations: {u0_mps: 0.1}}": True,
        "monte_carlo: {perturbations: {u0_mps: !Uniform 0.3}}": False,
        "monte_carlo: {perturbations: {u0_mps: !Beta {a: 1, b: 2}}}": False,
        "monte_carlo: {perturbations: {u0_mps: !Uniform {min: -0.3, max: 0.3, distribution: uniform}}}": False,
        "monte_carlo: {perturbations: {mass_kg: !Normal {mean: 0, stddev: 0.05, scale: percent}}}": False,
        "controllers: [{name: A, type: gtc, position_gain_Npm: 1}]": True,
        "controllers: [{name: A, type: mod, gain_intervals: 100}]": False,  # a tvlqr option on mod
    }
    work = tempfile.mkdtemp()
    for text, valid in forms.items():
        document = load(text)
        if bool(not errors_of(validator, document)) != valid:
            failures.append(f"{text}: the schema {'refuses' if valid else 'accepts'} it ({document})")
        study = os.path.join(work, "form.yaml")
        with open(study, "w", encoding="utf-8") as f:
            f.write(text + "\n")
        run = subprocess.run([perch, "validate", study], capture_output=True, text=True)
        if (run.returncode == 0) != valid:
            failures.append(f"{text}: perch validate exited {run.returncode}: {run.stderr.strip()}")

    shutil.rmtree(work)
    for failure in failures:
        print("FAIL:", failure)
    print(f"{len(shipped)} shipped configs, {len(hostile)} hostile configs ({len(LOADER_ONLY)} loader-only), "
          f"{len(forms)} tag forms checked")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
