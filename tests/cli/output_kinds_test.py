#!/usr/bin/python3
"""Outputs of one kind never replace outputs of another, and no two outputs share a name (issue 25).

- Item 9: a file counts as perch's only when it is of the same kind: `replay --records` does not
  replace a trace written by `simulate` or `replay --out`, and `simulate --out` / `replay --out` do
  not replace a `replay --records` file (exit 2, the file named, nothing changed). The same kind is
  still replaced without --force, and --force replaces the other kind.
- Item 10: names that would give two outputs one file name are refused before anything runs.
- Item 13: the lock is held by the folder, not by the lock file's presence: with .perch-lock
  deleted during a run, a second writer of the folder is still refused (exit 3).
- Item 13: standard output is an output too: a command whose stdout cannot be written (/dev/full)
  exits 3 saying so, instead of 0.

Usage: output_kinds_test.py PERCH_BINARY SOURCE_DIR
"""
import hashlib
import os
import subprocess
import sys
import signal
import tempfile
import time

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
STUDY = os.path.join(SOURCE, "configs", "paper_mc.yaml")
failures = []


def run(args, cwd):
    return subprocess.run([PERCH, *args], cwd=cwd, capture_output=True, text=True, timeout=120,
                          stdin=subprocess.DEVNULL)


def digest(folder):
    out = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                out[name] = hashlib.sha256(f.read()).hexdigest()
    return out


def expect(label, r, code, named=None):
    if r.returncode != code:
        failures.append(f"{label}: exit {r.returncode}, expected {code}: {r.stderr[-400:]}")
    elif named is not None and named not in r.stderr:
        failures.append(f"{label}: stderr does not name {named}: {r.stderr[-400:]}")


def expect_refused_unchanged(label, args, cwd, named):
    before = digest(cwd)
    expect(label, run(args, cwd), 2, named)
    if digest(cwd) != before:
        failures.append(f"{label}: a file changed though the command was refused")


def check_kinds(root):
    expect("mc", run(["mc", STUDY, "--samples", "4", "--out", "run", "--no-report", "--quiet"], root), 0)
    expect("simulate", run(["simulate", STUDY, "--out", "t.csv"], root), 0)
    expect("replay --records", run(["replay", "run", "--sample", "1", "--controller", "Mod", "--out", "tr.csv",
                                    "--records", "r.csv"], root), 0)
    replay = ["replay", "run", "--sample", "1", "--controller", "Mod"]
    expect_refused_unchanged("replay --records onto simulate's trace",
                             replay + ["--out", "x.csv", "--records", "t.csv"], root, "t.csv")
    expect_refused_unchanged("replay --records onto replay's trace",
                             replay + ["--out", "x.csv", "--records", "tr.csv"], root, "tr.csv")
    expect_refused_unchanged("simulate --out onto replay --records", ["simulate", STUDY, "--out", "r.csv"], root,
                             "r.csv")
    expect_refused_unchanged("replay --out onto replay --records", replay + ["--out", "r.csv"], root, "r.csv")
    # The same kind is perch's and replaced; --force replaces the other kind.
    expect("simulate onto its own trace", run(["simulate", STUDY, "--out", "t.csv"], root), 0)
    expect("replay --records onto records", run(replay + ["--out", "tr.csv", "--records", "r.csv"], root), 0)
    expect("simulate --out --force onto records", run(["simulate", STUDY, "--out", "r.csv", "--force"], root), 0)


STUDY_TEMPLATE = """name: names
vehicle:
  mass_kg: 0.235
  inertia_kgm2: 0.002
  arm_length_m: 0.075
  gravity_mps2: 9.82
  thrust_coefficient_Ns2: 0.0015
  motor_gain_per_s: 20
  max_thrust_ratio: 1.8
plan:
  time_scale: 2.0
  pitch_profile: cubic
  initial_speed_mps: 3.0
controllers:
{controllers}
cases:
{cases}
monte_carlo:
  samples: 4
  seed: 7
  perturbations:
    u0_mps: !Uniform {{min: -0.3, max: 0.3}}
"""

# (label, controllers, cases, the names the message must show): each pair of names gives two
# outputs one file name, or takes a name perch's own outputs use.
COLLISIONS = [
    ("sweep map_<c>_most_failing", ["Mod", "Mod_most_failing"], ["Case1"], ["Mod", "Mod_most_failing"]),
    ("tune_convergence_<c> with - and _", ["A-B", "A_B"], ["Case1"], ["A-B", "A_B"]),
    ("tune_convergence_<c> with . and _", ["A.B", "A_B"], ["Case1"], ["A.B", "A_B"]),
    ("the report's own OpenLoop", ["OpenLoop", "Mod"], ["Case1"], ["OpenLoop"]),
    ("simulate trace_<case>_<controller>", ["B_C", "C"], ["A", "A_B"], ["A", "B_C", "A_B"]),
]


def check_names(root):
    for label, controllers, cases, named in COLLISIONS:
        text = STUDY_TEMPLATE.format(controllers="\n".join(f"  - {{name: {c}, type: mod}}" for c in controllers),
                                     cases="\n".join(f"  - {{name: {c}, u0_mps: 0.1}}" for c in cases))
        path = os.path.join(root, "names.yaml")
        with open(path, "w") as f:
            f.write(text)
        r = run(["validate", path], root)
        expect(f"validate, {label}", r, 2, "names.yaml")
        for name in named:
            if r.returncode == 2 and name not in r.stderr:
                failures.append(f"validate, {label}: the message does not name {name}: {r.stderr[-400:]}")
        expect_refused_unchanged(f"simulate, {label}", ["simulate", path, "--case", cases[-1], "--controller",
                                                        controllers[-1], "--out", "trace.csv"], root, "names.yaml")
    # Names that only look alike, and the shipped configs, still load.
    for controllers in (["Mod", "Mod_most"], ["A-B", "AB"], ["GTC", "Mod"]):
        text = STUDY_TEMPLATE.format(controllers="\n".join(f"  - {{name: {c}, type: mod}}" for c in controllers),
                                     cases="  - {name: A, u0_mps: 0.1}\n  - {name: A_B, u0_mps: 0.1}")
        path = os.path.join(root, "fine.yaml")
        with open(path, "w") as f:
            f.write(text)
        expect(f"validate {controllers}", run(["validate", path], root), 0)


def check_stdout_full(root):
    if not os.path.exists("/dev/full"):
        return
    for args in (["validate", STUDY], ["mc", STUDY, "--samples", "4", "--out", "full", "--no-report"],
                 ["cases", os.path.join(SOURCE, "configs", "paper_cases.yaml"), "--out", "cases"]):
        with open("/dev/full", "w") as full:
            r = subprocess.run([PERCH, *args], cwd=root, stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
        expect(f"{args[0]} > /dev/full", r, 3, "standard output")


def check_lock_survives_unlink(root):
    out = os.path.join(root, "run")
    args = ["mc", STUDY, "--samples", "200000", "--out", out, "--no-report", "--quiet", "--threads", "1"]
    first = subprocess.Popen([PERCH, *args], cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        lock = os.path.join(out, ".perch-lock")
        for _ in range(200):
            if os.path.exists(lock) and os.path.getsize(lock) > 0:
                break
            time.sleep(0.05)
        os.unlink(lock)
        try:
            second = subprocess.run([PERCH, *args, "--resume"], cwd=root, capture_output=True, text=True, timeout=30)
            expect("a second writer after .perch-lock was deleted", second, 3, "another perch")
        except subprocess.TimeoutExpired:
            failures.append("a second writer after .perch-lock was deleted: it ran beside the first")
    finally:
        first.send_signal(signal.SIGTERM)
        first.wait(timeout=60)


def main():
    with tempfile.TemporaryDirectory() as scratch:
        check_lock_survives_unlink(scratch)
    with tempfile.TemporaryDirectory() as scratch:
        check_kinds(scratch)
    with tempfile.TemporaryDirectory() as scratch:
        check_stdout_full(scratch)
    with tempfile.TemporaryDirectory() as scratch:
        check_names(scratch)
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    print(f"output_kinds_test: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
