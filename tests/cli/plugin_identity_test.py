#!/usr/bin/python3
"""A plugin is one of a run's inputs (issue 28): perch mc records its content hash in
identity.json; after the plugin file changes, --resume, perch replay and perch merge refuse (exit 2,
naming plugins[0] and the file); perch gate judges the new build against the baseline's and names
both builds' hashes. A refused plugin (missing, not a library) is exit 2 with nothing written. The
law is tests/controllers/plugins/test_hold.cc; a "changed build" is the same library with a byte
appended (the dynamic loader ignores it, its content hash does not).

Usage: plugin_identity_test.py PERCH_BINARY PLUGIN
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

PERCH = os.path.realpath(sys.argv[1])
PLUGIN = os.path.realpath(sys.argv[2])
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_checks import fail, finish  # noqa: E402

STUDY = """name: plugged
plugins: [{plugin}]
controllers:
  - name: Hold
    type: test_hold
    pitch_gain_Nmprad: 0.6
  - name: GTC
    type: gtc
gate:
  max_success_rate_drop: 0.05
monte_carlo:
  samples: 48
  seed: 5
  perturbations:
    u0_mps: !Uniform {{min: -0.3, max: 0.3}}
    pitch0_rad: !Uniform {{min: -0.1, max: 0.1}}
"""


def perch(*args, cwd, expect=0):
    run = subprocess.run([PERCH, *args], cwd=cwd, capture_output=True, text=True)
    if run.returncode != expect:
        fail(f"perch {' '.join(args)} exited {run.returncode}, expected {expect}: {run.stderr.strip()[-600:]}")
    return run


def expect_refusal(run, *needles):
    for needle in needles:
        if needle not in run.stderr:
            fail(f"the refusal does not say {needle!r}: {run.stderr.strip()[-600:]}")


def main():
    work = tempfile.mkdtemp(prefix="perch_plugin_identity_")
    try:
        os.makedirs(os.path.join(work, "plug"))
        plugin = os.path.join(work, "plug", "libhold.so")
        shutil.copy(PLUGIN, plugin)
        with open(os.path.join(work, "study.yaml"), "w") as f:
            f.write(STUDY.format(plugin="plug/libhold.so"))
        run = perch("validate", "study.yaml", cwd=work)
        if f"plugins:\n  - {plugin}\n" not in run.stdout:
            fail(f"perch validate does not print the plugin's absolute path: {run.stdout[:300]}")
        perch("mc", "study.yaml", "--out", "run", "--threads", "1", "--quiet", "--no-report", cwd=work)
        perch("mc", "study.yaml", "--out", "run2", "--threads", "2", "--quiet", "--no-report", cwd=work)
        for name in ("records.csv", "summary.json"):
            with open(os.path.join(work, "run", name), "rb") as a, open(os.path.join(work, "run2", name), "rb") as b:
                if a.read() != b.read():
                    fail(f"{name} differs between --threads 1 and 2")
        with open(os.path.join(work, "run", "identity.json")) as f:
            inputs = json.load(f)["inputs"]
        if [i["key"] for i in inputs] != ["plugins[0]"] or inputs[0]["path"] != "plug/libhold.so":
            fail(f"identity.json's inputs: {inputs}")
        for k in (1, 2):
            perch("mc", "study.yaml", "--shard", f"{k}/2", "--out", f"shard{k}", "--quiet", "--no-report", cwd=work)
        perch("gate", "study.yaml", "--update-baseline", "base.json", cwd=work)
        with open(os.path.join(work, "base.json")) as f:
            hold = [v for v in json.load(f)["variants"] if v["name"] == "Hold"][0]
        if hold.get("plugin") != plugin or hold.get("plugin_hash") != inputs[0]["hash"]:
            fail(f"the baseline's Hold: plugin {hold.get('plugin')}, hash {hold.get('plugin_hash')}")

        with open(plugin, "ab") as f:  # another build of the same law
            f.write(b"\0")
        refused = perch("mc", "study.yaml", "--out", "run", "--resume", "--quiet", "--no-report", cwd=work, expect=2)
        expect_refusal(refused, "--resume refused: plugins[0] plug/libhold.so has changed since the run")
        refused = perch("replay", "run", "--sample", "3", cwd=work, expect=2)
        expect_refusal(refused, "replay refused: plugins[0] " + plugin + " has changed since the run in run")
        refused = perch("merge", "shard1", "shard2", "--out", "merged", cwd=work, expect=2)
        expect_refusal(refused, "merge refused: plugins[0] " + plugin + " has changed since the run in shard1")
        if os.path.exists(os.path.join(work, "merged")) and os.listdir(os.path.join(work, "merged")):
            fail("a refused merge wrote into its output folder")
        gate = perch("gate", "study.yaml", "--baseline", "base.json", "--report", "gate.json", cwd=work)
        if "plugin law Hold (test_hold): baseline " + plugin + " hash " + inputs[0]["hash"] not in gate.stdout \
                or "(another build)" not in gate.stdout or "Hold (changed)" not in gate.stdout:
            fail(f"the gate does not name both builds and the changed variant: {gate.stdout[:900]}")
        with open(os.path.join(work, "gate.json")) as f:
            pairs = json.load(f).get("plugins", [])
        if len(pairs) != 1 or pairs[0]["baseline"]["hash"] == pairs[0]["current"]["hash"]:
            fail(f"gate.json's plugins: {pairs}")

        for name, text in (("missing", "plugins: [plug/libnone.so]"), ("text", "plugins: [study.yaml]")):
            with open(os.path.join(work, name + ".yaml"), "w") as f:
                f.write(f"name: {name}\n{text}\ncontrollers:\n  - name: Hold\n    type: test_hold\n")
            refused = perch("mc", name + ".yaml", "--out", "out_" + name, cwd=work, expect=2)
            expect_refusal(refused, name + ".yaml:2: plugins[0] = ")
            if os.path.exists(os.path.join(work, "out_" + name)):
                fail(f"a refused plugin ({name}) left an output folder")
    finally:
        shutil.rmtree(work)
    return finish("plugin_identity_test: identity, refusals on a changed plugin, the gate's two builds: PASS")


if __name__ == "__main__":
    sys.exit(main())
