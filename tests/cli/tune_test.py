#!/usr/bin/env python3
"""perch tune through the binary (issue 16): a tiny study tuned for two controllers; tuned.yaml runs
as it is; the held-out rates in tune.json are those of a plain `perch mc` with the validation seed
(tuned.yaml for the tuned variant, the study for the untuned one); bad input is exit 2 before any
folder is written; Ctrl-C keeps the best point so far with complete: false and exit 130.

Usage: tune_test.py PERCH SOURCE_DIR
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

PERCH, SOURCE = sys.argv[1], sys.argv[2]
FAILURES = []


def check(ok, what):
    if not ok:
        FAILURES.append(what)
        print("FAIL:", what)


def run(*args, cwd, expect=0):
    p = subprocess.run([PERCH, *args], cwd=cwd, capture_output=True, text=True)
    check(p.returncode == expect, f"perch {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


def study(tune):
    with open(os.path.join(SOURCE, "configs", "paper_mc.yaml")) as f:
        text = f.read()
    return text.replace("name: paper_mc", "name: tune_test") + "\ntune:\n" + tune


def variant(summary, name):
    return next(v for v in summary["variants"] if v["name"] == name)


with tempfile.TemporaryDirectory() as tmp:
    with open(os.path.join(tmp, "study.yaml"), "w") as f:
        f.write(study("  training_samples: 40\n  validation_samples: 120\n  max_evaluations: 10\n"
                      "  seed: 5\n  validation_seed: 9\n"))
    run("tune", "study.yaml", "--controller", "Mod", "--controller", "LQR", "--out", "t", "--no-report", cwd=tmp)
    with open(os.path.join(tmp, "t", "tune.json")) as f:
        tune = json.load(f)
    check(tune["complete"] is True, "tune.json complete")
    check([c["controller"] for c in tune["controllers"]] == ["Mod", "LQR"], "both controllers in tune.json")
    for c in tune["controllers"]:
        check(len(c["evaluations"]) == 10, f"{c['controller']}: 10 evaluations")
        check(all("rate" in e and "surrogate" in e for e in c["evaluations"]), "every evaluation has both")
        check(c["validation"]["seed"] == 9 and c["validation"]["samples"] == 120, "the validation seed and size")
    # The tuned study runs as it is, and its mc with the validation seed gives the held-out rates.
    run("mc", "t/tuned.yaml", "--seed", "9", "--samples", "120", "--out", "mc_tuned", "--no-report", cwd=tmp)
    run("mc", "study.yaml", "--seed", "9", "--samples", "120", "--out", "mc_untuned", "--no-report", cwd=tmp)
    with open(os.path.join(tmp, "mc_tuned", "summary.json")) as f:
        tuned_mc = json.load(f)
    with open(os.path.join(tmp, "mc_untuned", "summary.json")) as f:
        untuned_mc = json.load(f)
    for c in tune["controllers"]:
        name, v = c["controller"], c["validation"]
        check(variant(tuned_mc, name)["successes"] == v["tuned"]["successes"],
              f"{name}: held-out tuned successes {v['tuned']['successes']} vs perch mc of tuned.yaml "
              f"{variant(tuned_mc, name)['successes']}")
        check(variant(untuned_mc, name)["successes"] == v["untuned"]["successes"],
              f"{name}: held-out untuned successes vs perch mc of the study")
    # The untuned variants of tuned.yaml are the study's (GTC was not tuned).
    check(variant(tuned_mc, "GTC")["successes"] == variant(untuned_mc, "GTC")["successes"], "GTC untouched")

    # Bad input: an unknown controller, a parameter the variant lacks; no folder written.
    run("tune", "study.yaml", "--controller", "Nope", "--out", "bad1", cwd=tmp, expect=2)
    with open(os.path.join(tmp, "bad.yaml"), "w") as f:
        f.write(study("  parameters: {x_error_m: {}}\n"))
    p = run("tune", "bad.yaml", "--controller", "GTC", "--out", "bad2", cwd=tmp, expect=2)
    check("tune.parameters.x_error_m: controller GTC (type gtc) has no numeric option" in p.stderr, p.stderr)
    check(not os.path.exists(os.path.join(tmp, "bad1")) and not os.path.exists(os.path.join(tmp, "bad2")),
          "no folder for bad input")

    # Ctrl-C: the best point so far, complete false, exit 130, tuned.yaml still runnable.
    with open(os.path.join(tmp, "long.yaml"), "w") as f:
        f.write(study("  training_samples: 200\n  max_evaluations: 100000\n"))
    p = subprocess.Popen([PERCH, "tune", "long.yaml", "--controller", "GTC", "--out", "int", "--no-report"], cwd=tmp,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not os.path.exists(os.path.join(tmp, "int", "study.resolved.yaml")):
        time.sleep(0.1)
    time.sleep(3)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    check(p.returncode == 130, f"Ctrl-C: exit {p.returncode}, expected 130\n{err}")
    with open(os.path.join(tmp, "int", "tune.json")) as f:
        partial = json.load(f)
    check(partial["complete"] is False and partial["controllers"][0]["complete"] is False, "complete: false")
    check(len(partial["controllers"][0]["evaluations"]) >= 1, "the evaluations so far are kept")
    run("mc", "int/tuned.yaml", "--samples", "20", "--out", "mc_int", "--no-report", cwd=tmp)

if FAILURES:
    print(f"{len(FAILURES)} failures")
    sys.exit(1)
print("ok")
