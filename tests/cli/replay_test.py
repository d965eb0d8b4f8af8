#!/usr/bin/python3
"""perch replay against the records it names (cli/replay_command.cc).

For every kind of folder perch writes (mc with --seed/--samples overrides, a shard, a merge, mc over
a study's cases, cases, a uniform and an adaptive sweep, rare --out), replaying passing and failing
records with `perch replay DIR --sample I --records FILE` must give rows equal, byte for byte in
every column the two files share, to the folder's own records. Also: a study with a sweep: section
is refused in the STUDY form, an unknown --controller lists the valid names in every subcommand
that takes one, and replay and simulate name the failed criteria. And every such folder records its
identity.json: a copy with an edited seed or gain in study.resolved.yaml, an edited rare.json, or a
symlink in place of study.resolved.yaml is refused by replay (exit 2, naming the file and the field)
and by merge and resume where they apply; without identity.json (an older perch) replay runs with a note.

Usage: replay_test.py PERCH_BINARY SOURCE_DIR
"""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_checks import fail, finish  # noqa: E402


def perch(*args, expect=0):
    run = subprocess.run([PERCH, *args], capture_output=True, text=True)
    if run.returncode != expect:
        fail(f"perch {' '.join(args)} exited {run.returncode}, expected {expect}: {run.stderr.strip()[-400:]}")
    return run


def read_rows(path):
    """The rows of a perch CSV (its header on the first line) as dicts of strings."""
    if not os.path.exists(path):
        fail(f"{path}: missing")
        return [{"sample": "0", "success": "1"}]
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pick_samples(records, count=2):
    """The first `count` samples with a passing and with a failing row, and the last sample."""
    passing, failing = [], []
    for row in records:
        bucket = passing if row["success"] == "1" else failing
        if row["sample"] not in bucket and len(bucket) < count:
            bucket.append(row["sample"])
    return sorted(set(passing + failing + [records[-1]["sample"]]), key=int)


def compare(replayed, reference, key, label):
    """Every replayed row against the reference row of the same key, in every shared column."""
    shared = [c for c in replayed[0].keys() if c in reference[0].keys()]
    index = {key(row): row for row in reference}
    for row in replayed:
        ref = index.get(key(row))
        if ref is None:
            fail(f"{label}: no reference row for {key(row)}")
            continue
        for column in shared:
            # cases.csv writes a margin without contact as nan, records.csv leaves it empty.
            if column.startswith("margin_") and row[column] == "" and ref[column] == "nan":
                continue
            if row[column] != ref[column]:
                fail(f"{label} {key(row)}: {column} = {row[column]} replayed, {ref[column]} recorded")
    if "success" not in shared or "u_mps" not in shared:
        fail(f"{label}: the replayed and recorded rows share no result columns ({shared})")


def check_folder(folder, work, samples=None, reference=None, key=None, extra=()):
    records_path = os.path.join(folder, "records.csv")
    reference = reference or read_rows(records_path)
    samples = samples or pick_samples(reference)
    key = key or (lambda row: (row["sample"], row["controller"]))
    replayed = []
    for s in samples:
        out = os.path.join(work, "replay.records.csv")
        run = perch("replay", folder, "--sample", s, "--records", out, "--out", os.path.join(work, "trace.csv"), *extra)
        if run.returncode != 0:
            continue
        rows = read_rows(out)
        if not rows:
            fail(f"replay {folder} --sample {s}: --records wrote no rows")
        replayed += rows
        if "margins" not in run.stdout:
            fail(f"replay {folder} --sample {s}: no margins printed:\n{run.stdout}")
    if replayed:
        compare(replayed, reference, key, f"replay {os.path.basename(folder)}")
    return replayed


def tampered(folder, name):
    """A fresh copy of folder (the original stays intact for the other checks)."""
    copy = folder + "." + name
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(folder, copy, symlinks=True)
    return copy


def edit(path, pattern, replacement):
    text = open(path).read()
    changed = re.sub(pattern, replacement, text, count=1, flags=re.M)
    if changed == text:
        fail(f"{path}: {pattern} not found to edit")
    open(path, "w").write(changed)


def expect_refused(args, texts, label):
    run = perch(*args, expect=2)
    for text in texts:
        if text not in run.stderr:
            fail(f"{label}: expected {text!r} in the refusal, got: {run.stderr.strip()[-600:]}")


def check_identity(folder, seeded=True):
    """identity.json guards the folder's study.resolved.yaml against edits and symlinks."""
    if not os.path.isfile(os.path.join(folder, "identity.json")):
        fail(f"{folder}: no identity.json")
        return
    replay = ["replay", None, "--sample", "0", "--out", os.path.join(folder + ".t", "t.csv")]
    if seeded:
        copy = tampered(folder, "seed")
        edit(os.path.join(copy, "study.resolved.yaml"), r"^(  seed: )([0-9]+)$", r"\g<1>12345")
        expect_refused([replay[0], copy] + replay[2:], [copy + "/study.resolved.yaml has changed since perch wrote it",
                                                        "monte_carlo.seed (now 12345)"], f"{folder} with its seed edited")
    copy = tampered(folder, "gain")
    edit(os.path.join(copy, "study.resolved.yaml"), r"^(    position_gain_Npm: )(\S+)$", r"\g<1>0.123")
    expect_refused([replay[0], copy] + replay[2:], ["position_gain_Npm (now 0.123)"], f"{folder} with a gain edited")
    copy = tampered(folder, "symlink")
    os.rename(os.path.join(copy, "study.resolved.yaml"), os.path.join(copy, "same.yaml"))
    os.symlink("same.yaml", os.path.join(copy, "study.resolved.yaml"))
    expect_refused([replay[0], copy] + replay[2:], [copy + "/study.resolved.yaml is a symlink"],
                   f"{folder} with a symlinked study")
    copy = tampered(folder, "older")
    os.remove(os.path.join(copy, "identity.json"))
    run = perch(replay[0], copy, *replay[2:])
    if "note: " + copy + " has no identity.json" not in run.stderr:
        fail(f"{folder} without identity.json: no note that it was not checked: {run.stderr}")


def small_sweep(config, out):
    text = open(config).read()
    text = re.sub(r"points: [0-9]+", "points: 9", text)
    text = re.sub(r"inner_samples: [0-9]+", "inner_samples: 4", text)
    open(out, "w").write(text)


def main():
    work = tempfile.mkdtemp(prefix="perch_replay_test.")
    try:
        os.chdir(work)
        shutil.copytree(os.path.join(SOURCE, "configs"), "configs")

        # mc with overrides: the folder's own seed and sample count, not the YAML's.
        perch("mc", "configs/paper_mc.yaml", "--seed", "99", "--samples", "40", "--threads", "2", "--no-report",
              "--quiet", "--out", "mc99")
        resolved = open("mc99/study.resolved.yaml").read()
        if not re.search(r"\bseed: 99\b", resolved) or not re.search(r"\bsamples: 40\b", resolved):
            fail("mc99/study.resolved.yaml does not hold --seed 99 --samples 40")
        check_folder("mc99", work)
        check_folder("mc99", work, samples=["5"], extra=("--controller", "Mod"))

        # A discrete flight computer with sensor noise: the run index selects the noise.
        perch("mc", "configs/wind_noise.yaml", "--samples", "24", "--threads", "2", "--no-report", "--quiet",
              "--out", "wind")
        check_folder("wind", work)

        # Shards and their merge.
        for k in ("1", "2"):
            perch("mc", "configs/paper_mc.yaml", "--samples", "40", "--seed", "99", "--shard", k + "/2", "--quiet",
                  "--out", "shard" + k)
        perch("merge", "shard2", "shard1", "--out", "merged", "--quiet")
        check_folder("shard2", work)
        check_folder("merged", work)

        # mc over a study's cases, and perch cases (cases.csv: the case name is the key).
        perch("mc", "configs/paper_cases.yaml", "--threads", "2", "--no-report", "--quiet", "--out", "mc_cases")
        check_folder("mc_cases", work)
        perch("cases", "configs/paper_cases.yaml", "--quiet", "--out", "cases")
        case_rows = read_rows("cases/cases.csv")
        names = list(dict.fromkeys(row["case"] for row in case_rows))
        samples = [str(names.index(row["case"])) for row in case_rows if row["success"] == "0"][:2] + ["0"]
        check_folder("cases", work, samples=sorted(set(samples), key=int), reference=case_rows,
                     key=lambda row: (names[int(row["sample"])] if "sample" in row else row["case"], row["controller"]))

        # Sweeps: the run number maps to the grid point and its inner sample, uniform and adaptive.
        small_sweep("configs/sweep_u0_z0.yaml", "sweep_small.yaml")
        perch("sweep", "sweep_small.yaml", "--threads", "2", "--no-report", "--quiet", "--out", "sweep")
        check_folder("sweep", work)
        perch("sweep", "sweep_small.yaml", "--adaptive", "--threads", "2", "--no-report", "--quiet", "--out",
              "adaptive")
        adaptive = read_rows("adaptive/records.csv")
        check_folder("adaptive", work, samples=pick_samples(adaptive) + [adaptive[len(adaptive) // 2]["sample"]])

        # A sweep over controller options: the replay rebuilds the grid point's controller (a replay with
        # the study's own Mod would give other bits wherever the swept gains differ from its values).
        small_sweep("configs/sweep_gains_mod.yaml", "gains_small.yaml")
        perch("sweep", "gains_small.yaml", "--threads", "2", "--no-report", "--quiet", "--out", "gains")
        gains = read_rows("gains/records.csv")
        check_folder("gains", work, samples=sorted(set(pick_samples(gains) + ["0"]), key=int))

        # A path that is neither: said so, with what was expected (issue 26 item 10).
        run = perch("replay", "nosuchdir", "--sample", "0", expect=2)
        if "nosuchdir: no such file or folder. Expected a run folder perch wrote" not in run.stderr:
            fail(f"replay of a missing path: {run.stderr}")

        # The STUDY form refuses a study with a sweep, pointing to the run-folder form.
        run = perch("replay", "sweep_small.yaml", "--sample", "5", expect=2)
        if "sweep" not in run.stderr or "RUN_DIR" not in run.stderr:
            fail(f"replay of a sweep study: expected a refusal naming the sweep and RUN_DIR, got: {run.stderr}")

        # rare --out: the importance-sampling draws are addressable by their index.
        perch("rare", "configs/rare_mod.yaml", "--controller", "Mod", "--samples", "60", "--threads", "2",
              "--out", "rare")
        check_folder("rare", work)
        perch("rare", "configs/rare_mod.yaml", "--controller", "Mod", "--samples", "60", "--out", "rare", expect=2)
        perch("replay", "rare", "--sample", "3", "--controller", "GTC", expect=2)

        # Unknown --controller: every subcommand that takes one lists the valid names.
        for args in (["replay", "mc99", "--sample", "1"], ["replay", "configs/paper_mc.yaml", "--sample", "1"],
                     ["simulate", "configs/paper_mc.yaml"], ["sensitivity", "configs/paper_mc.yaml", "--out", "s"],
                     ["rare", "configs/rare_mod.yaml"]):
            run = perch(*args, "--controller", "NoSuch", expect=2)
            if "GTC, Mod" not in run.stderr:
                fail(f"perch {' '.join(args)} --controller NoSuch: the valid names are not listed: {run.stderr}")

        # Failed criteria named as perch cases names them.
        failing = next(r for r in read_rows("mc99/records.csv") if r["success"] == "0" and r["outcome"] == "contact")
        run = perch("replay", "mc99", "--sample", failing["sample"], "--controller", failing["controller"],
                    "--out", "t.csv")
        failed = [c[len("margin_"):].rsplit("_", 1)[0] for c in failing if c.startswith("margin_")
                  and failing[c] != "" and float(failing[c]) < 0]
        if "FAIL (" + ", ".join(failed) + ")" not in run.stdout:
            fail(f"replay does not name the failed criteria {failed}: {run.stdout}")
        run = perch("simulate", "configs/paper_cases.yaml", "--case", names[0], "--controller", "GTC", "--out", "t.csv")
        table = perch("cases", "configs/paper_cases.yaml", "--out", "c2").stdout
        verdict = re.search(rf"^{names[0]}-GTC .*  (pass|FAIL.*)$", table, re.M)
        if verdict is None or not run.stdout.rstrip().splitlines()[0].endswith(verdict.group(1)):
            fail(f"simulate does not name the verdict as cases does ({verdict and verdict.group(1)}): {run.stdout}")

        # identity.json in every kind of folder; merge and resume check it too.
        for folder in ("mc99", "shard2", "merged", "mc_cases", "cases", "sweep", "gains", "rare"):
            check_identity(folder, seeded=folder not in ("mc_cases", "cases"))
        copy = tampered("rare", "proposal")
        edit(os.path.join(copy, "rare.json"), r'"nominal_fraction": [0-9.e+-]+', '"nominal_fraction": 0.5')
        expect_refused(["replay", copy, "--sample", "0", "--out", "t.csv"],
                       [copy + "/rare.json has changed since perch wrote it"], "rare with rare.json edited")
        copy = tampered("shard1", "seed")
        edit(os.path.join(copy, "study.resolved.yaml"), r"^(  seed: )([0-9]+)$", r"\g<1>12345")
        expect_refused(["merge", "shard2", copy, "--out", "merged_tampered"],
                       ["merge refused: " + copy + "/study.resolved.yaml has changed", "monte_carlo.seed"],
                       "merge of a tampered shard")
        perch("mc", "configs/paper_mc.yaml", "--samples", "40", "--seed", "99", "--threads", "2", "--no-report",
              "--quiet", "--out", "resumable")
        copy = tampered("resumable", "gain")
        edit(os.path.join(copy, "study.resolved.yaml"), r"^(    position_gain_Npm: )(\S+)$", r"\g<1>0.123")
        expect_refused(["mc", "configs/paper_mc.yaml", "--samples", "40", "--seed", "99", "--resume", "--quiet",
                        "--no-report", "--out", copy], ["--resume refused: " + copy + "/study.resolved.yaml has changed"],
                       "resume of a folder whose study.resolved.yaml was edited")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return finish("replay_test: every replayed record equals its row")


if __name__ == "__main__":
    sys.exit(main())
