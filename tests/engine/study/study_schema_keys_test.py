#!/usr/bin/env python3
"""Every key, one study each (issue 26, item 6): the keys the schema of `perch schema` describes and
the keys the loader accepts are the same at every map of the format, and a study that gives one key
alone is accepted by both `perch validate` and the JSON Schema (python3-jsonschema, draft 2020-12);
the same value quoted ('0.235') where a number, an integer or a boolean is expected is refused by both.

The loader's keys at a map are the ones its unknown-key message lists ("known keys here: ..."), asked
for with a key no map has. A key the loader reads in code but no table lists (as a controller entry's
initial_rotors was) is found here twice: the schema lacks it, and the study that gives it fails the
schema.

Usage: study_schema_keys_test.py PERCH SOURCE_DIR
"""
import copy
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import jsonschema

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_schema_test import errors_of, load  # noqa: E402  (the YAML loader with perch's tags)

UNKNOWN = "no_such_key_of_any_map"
AXIS = {"target": "u0_mps", "min": -0.1, "max": 0.1, "points": 5}

# Each map of the format: (its name in the failures, a study around it, the path to it in that study,
# where its keys are in the schema). The schema's $defs name the sections; the rest are read in code.
def maps(schema):
    defs = schema["$defs"]
    found = [("(top level)", {}, [], schema["properties"])]
    contexts = {
        "simulation.solver": ({"simulation": {"solver": {}}}, ["simulation", "solver"]),
        "flight_computer.noise": ({"flight_computer": {"noise": {}}}, ["flight_computer", "noise"]),
        "sweep": ({"sweep": {"axes": [AXIS]}}, ["sweep"]),
        "sweep.axes[]": ({"sweep": {"axes": [dict(AXIS)]}}, ["sweep", "axes", 0]),
        # Both or neither (the loader-only rule "gate"): each key's study gives the other too.
        "gate": ({"gate": {"reference": "GTC", "candidate": "Mod"}}, ["gate"]),
        "tune.parameters.*": ({"tune": {"parameters": {"position_gain_Npm": {}}}},
                              ["tune", "parameters", "position_gain_Npm"]),
    }
    for name, definition in defs.items():
        if not name.startswith("section."):
            continue
        path_text = name[len("section."):].replace(".item", "[]")
        base, path = contexts.get(path_text, ({path_text: {}}, [path_text]))
        if "." in path_text and path_text not in contexts:
            raise SystemExit(f"no study context for the nested section {path_text}: add one to contexts")
        found.append((path_text, base, path, definition["properties"]))
    controller = defs["controller"]
    for by_type in controller["allOf"]:
        type_name = by_type["if"]["properties"]["type"]["const"]
        keys = dict(controller["properties"])
        keys.update(by_type["then"]["properties"])
        found.append((f"controllers[] type {type_name}", {"controllers": [{"name": "A", "type": type_name}]},
                      ["controllers", 0], keys))
    found.append(("cases[]", {"cases": [{"name": "c1"}]}, ["cases", 0], defs["case"]["properties"]))
    # A wind needs drag (the loader-only rule "wind").
    found.append(("monte_carlo.perturbations", {"monte_carlo": {"perturbations": {"drag_coefficient_Nspm": 0.047}}},
                  ["monte_carlo", "perturbations"], defs["perturbations"]["properties"]))
    found.append(("gate.envelope_tolerances", {"gate": {"envelope_tolerances": {}}},
                  ["gate", "envelope_tolerances"], defs["envelope_tolerances"]["properties"]))
    return found


# A value for each key whose schema gives no default a study can repeat (a section, a name, a key
# whose default means "absent"), by key, or by "map key" where the key means different things.
EXAMPLES = {
    "name": "study_keys",
    "controllers": [{"name": "A", "type": "gtc"}],
    "cases": [{"name": "c1"}],
    "cases_file": "cases.csv",
    "solver": {},
    "noise": {},
    "perturbations": {"u0_mps": 0.1},
    "axes": [AXIS],
    "envelope_tolerances": {},
    "parameters": {},
    "flight_computer": {},
    "(top level) sweep": {"axes": [AXIS]},
    "controllers[] type gtc name": "A",
    "controllers[] type gtc type": "gtc",
    "controllers[] type mod name": "A",
    "controllers[] type mod type": "mod",
    "controllers[] type tvlqr name": "A",
    "controllers[] type tvlqr type": "tvlqr",
    "sweep.axes[] points": 5,
    "gate reference": "GTC",
    "gate candidate": "Mod",
    "ablation controller": "GTC",
    "cases[] name": "c1",
    "sweep.axes[] target": "u0_mps",
    "initial_rotors": "hover",
}


def value_for(map_name, key, prop):
    for example in (f"{map_name} {key}", key):
        if example in EXAMPLES:
            return copy.deepcopy(EXAMPLES[example])
    if map_name == "gate.envelope_tolerances":
        return {"q50": 0.1}
    if map_name == "monte_carlo.perturbations":
        return {"!Uniform": {"min": 0.0, "max": 0.1}}
    if "default" in prop and prop["default"] != "":
        return prop["default"]
    if map_name == "(top level)" or "$ref" in prop:
        return {}
    return None


def put(document, path, key, value):
    target = document
    for step in path:
        target = target[step]
    target[key] = value
    return document


def to_yaml(value):
    """The JSON form back to perch's YAML: {"!Uniform": {...}} is the tag !Uniform {...}."""
    if isinstance(value, dict):
        if len(value) == 1 and next(iter(value)).startswith("!"):
            tag, inner = next(iter(value.items()))
            return f"{tag} {to_yaml(inner)}"
        return "{" + ", ".join(f"{k}: {to_yaml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(to_yaml(v) for v in value) + "]"
    return json.dumps(value)


def validate(perch, work, document):
    study = os.path.join(work, "study.yaml")
    with open(study, "w", encoding="utf-8") as f:
        for key, value in document.items():
            f.write(f"{key}: {to_yaml(value)}\n")
    return subprocess.run([perch, "validate", study], capture_output=True, text=True)


def loader_keys(perch, work, base, path):
    run = validate(perch, work, put(copy.deepcopy(base), path, UNKNOWN, 1))
    match = re.search(r"known keys here: ([^)]*)\)", run.stderr)
    if run.returncode != 2 or match is None:
        return None, run.stderr.strip()
    return [k.strip() for k in match.group(1).split(",")], ""


def main():
    perch, source, plugin = sys.argv[1], sys.argv[2], sys.argv[3]
    EXAMPLES["plugins"] = [plugin]  # a built plugin (absolute), which perch validate opens
    schema = json.loads(subprocess.run([perch, "schema"], check=True, capture_output=True, text=True).stdout)
    validator = jsonschema.Draft202012Validator(schema)
    work = tempfile.mkdtemp()
    with open(os.path.join(work, "cases.csv"), "w", encoding="utf-8") as f:
        f.write("name,u0_mps\nfrom_file,0.1\n")
    failures = []
    studies = 0
    for map_name, base, path, properties in maps(schema):
        known, error = loader_keys(perch, work, base, path)
        if known is None:
            failures.append(f"{map_name}: no unknown-key message listing the loader's keys: {error}")
            continue
        for key in sorted(set(known) - set(properties)):
            failures.append(f"{map_name}: the loader accepts {key}, the schema does not describe it")
        for key in sorted(set(properties) - set(known)):
            failures.append(f"{map_name}: the schema describes {key}, the loader does not accept it")
        for key in list(properties) + [k for k in known if k not in properties]:
            value = value_for(map_name, key, properties.get(key, {}))
            if value is None:
                failures.append(f"{map_name}: no example value for {key}: add one to EXAMPLES")
                continue
            document = put(copy.deepcopy(base), path, key, value)
            studies += 1
            run = validate(perch, work, document)
            if run.returncode != 0:
                failures.append(f"{map_name}.{key} = {value}: perch validate exited {run.returncode}: "
                                f"{run.stderr.strip()}")
            for e in errors_of(validator, load(json.dumps(document))):
                failures.append(f"{map_name}.{key} = {value}: the schema refuses it: {list(e.path)}: {e.message}")
            # One rule for quoted numbers: '0.235' is text, refused by both where a number, an
            # integer or a boolean is expected.
            if properties.get(key, {}).get("type") in ("number", "integer", "boolean") and not isinstance(value, dict):
                quoted = put(copy.deepcopy(base), path, key, json.dumps(value))
                studies += 1
                run = validate(perch, work, quoted)
                if run.returncode != 2 or "quoted" not in run.stderr:
                    failures.append(f"{map_name}.{key} = '{value}': perch validate exited {run.returncode}, expected "
                                    f"2 naming the quotes: {run.stderr.strip()}")
                if not errors_of(validator, load(json.dumps(quoted))):
                    failures.append(f"{map_name}.{key} = '{value}': the schema accepts a quoted number")
    shutil.rmtree(work)
    for failure in failures:
        print("FAIL:", failure)
    print(f"{studies} one-key studies (quoted numbers included) checked against perch validate and the schema")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
