#!/usr/bin/python3
"""Every subcommand of perch against a table of hostile paths (issue 14).

Each path argument of each subcommand, input or output, is given in turn a directory, a FIFO,
/dev/zero, a symlink loop, a dangling symlink, a path on a read-only mount (when this machine lets
us make one), a regular file where a folder belongs, a file perch did not write, and an input of
the same command used as its output. perch must refuse every one: exit 2 (bad input) or 3 (a
run-time failure such as a read-only file system), the path named on stderr, no hang (each case
runs under a timeout) and no file changed: the case's folder is fingerprinted (type, mode, size,
contents, link targets, device numbers) before and after. The /dev/zero cases use a device node
(1, 5) made in the case folder (skipped where mknod is not allowed): an earlier perch, run as root,
replaced the machine's /dev/zero with a regular file by temp-file-plus-rename.

Every input of a command is also never written (issue 25, item 1): every writing command is given,
with --force, the folder that holds its study, the study's cases_file and the gate's baseline, and
each of those files as an output file; each must be refused, naming the input, with nothing
changed. And `perch report` never writes through a symlink planted in the folder (item 2).

Usage: hostile_paths_test.py PERCH_BINARY SOURCE_DIR [FILTER]
"""
import hashlib
import os
import shutil
import stat
import subprocess
import sys
import tempfile

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
FILTER = sys.argv[3] if len(sys.argv) > 3 else ""
TIMEOUT_S = 20
failures = []
checked = []  # the cases run, so that a filter that matches nothing is seen
DEVICES = False  # whether device nodes can be made (root): set in main()

STUDY = """name: hostile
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
  - {name: GTC, type: gtc}
  - {name: Mod, type: mod}
cases:
  - {name: Case1, u0_mps: 0.2}
monte_carlo:
  samples: 16
  seed: 7
  sampler: pseudo_random
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Uniform {min: -0.3, max: 0.3}
gate:
  significance: 0.01
tune:
  max_evaluations: 2
  training_samples: 4
  validation_samples: 4
"""

SWEEP_STUDY = STUDY.replace("name: hostile", "name: hostile_sweep").replace("gate:\n  significance: 0.01\n", "") + \
    "sweep:\n  axes:\n    - {target: z0_m, min: -0.1, max: 0.1, points: 3}\n  inner_samples: 0\n  refinement_levels: 1\n"


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def run(args, cwd, timeout=TIMEOUT_S):
    return subprocess.run([PERCH, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def fingerprint(root):
    """Everything a command could change under `root`, without following links."""
    entries = {}
    for folder, dirs, files in os.walk(root, followlinks=False):
        for name in sorted(dirs + files):
            path = os.path.join(folder, name)
            st = os.lstat(path)
            key = os.path.relpath(path, root)
            if stat.S_ISLNK(st.st_mode):
                entries[key] = ("link", os.readlink(path))
            elif stat.S_ISREG(st.st_mode):
                with open(path, "rb") as f:
                    entries[key] = ("file", stat.S_IMODE(st.st_mode), hashlib.sha256(f.read()).hexdigest())
            elif stat.S_ISDIR(st.st_mode):
                entries[key] = ("dir", stat.S_IMODE(st.st_mode))
            else:
                entries[key] = ("special", stat.S_IFMT(st.st_mode), st.st_rdev)
    return entries


def build_fixture(root):
    """A study, a finished mc run, two shards of one and a baseline: the inputs every row starts from."""
    with open(os.path.join(root, "study.yaml"), "w") as f:
        f.write(STUDY)
    with open(os.path.join(root, "sweep.yaml"), "w") as f:
        f.write(SWEEP_STUDY)
    with open(os.path.join(root, "user.txt"), "w") as f:
        f.write("a file perch did not write\n")
    os.makedirs(os.path.join(root, "data"))
    with open(os.path.join(root, "data", "cases.csv"), "w") as f:
        f.write("name,u0_mps\na,0.1\n")
    with open(os.path.join(root, "outer.yaml"), "w") as f:
        f.write(STUDY.replace("name: hostile", "name: hostile_outer") + "cases_file: data/cases.csv\n")
    with open(os.path.join(root, "outer_sweep.yaml"), "w") as f:
        f.write(SWEEP_STUDY.replace("name: hostile_sweep", "name: hostile_outer_sweep") + "cases_file: data/cases.csv\n")
    steps = [["gate", "outer.yaml", "--update-baseline", "data/base.json", "--threads", "1"],
             ["mc", "study.yaml", "--out", "run", "--quiet", "--no-report", "--threads", "1"],
             ["mc", "study.yaml", "--out", "s1", "--shard", "1/2", "--quiet", "--threads", "1"],
             ["mc", "study.yaml", "--out", "s2", "--shard", "2/2", "--quiet", "--threads", "1"],
             ["gate", "study.yaml", "--update-baseline", "base.json", "--threads", "1"]]
    for args in steps:
        r = run(args, root, timeout=300)
        if r.returncode != 0:
            raise SystemExit(f"fixture: perch {' '.join(args)} exited {r.returncode}: {r.stderr}")


class ReadOnlyMount:
    """A read-only bind mount of `folder` onto itself, when the machine allows one (root, mount namespace)."""

    def __init__(self, folder):
        self.folder = folder
        self.mounted = False

    def __enter__(self):
        os.makedirs(self.folder, exist_ok=True)
        with open(os.path.join(self.folder, "existing.csv"), "w") as f:
            f.write("kept\n")
        bind = subprocess.run(["mount", "--bind", self.folder, self.folder], capture_output=True)
        if bind.returncode == 0:
            self.mounted = True
            ro = subprocess.run(["mount", "-o", "remount,ro,bind", self.folder], capture_output=True)
            if ro.returncode != 0:
                self.__exit__(None, None, None)
        return self

    def __exit__(self, *exc):
        if self.mounted:
            subprocess.run(["umount", self.folder], capture_output=True)
            self.mounted = False


# How each hostile kind is made at `path` (relative to the case folder) and the argument it yields.
def make_directory(case, path):
    os.makedirs(os.path.join(case, path))
    with open(os.path.join(case, path, "keep.txt"), "w") as f:
        f.write("keep\n")
    return path


def make_fifo(case, path):
    os.mkfifo(os.path.join(case, path))
    return path


def make_dev_zero(case, path):
    """A character device like /dev/zero (1, 5), made in the case folder: were perch to replace it,
    only this copy would be lost, never the machine's /dev/zero."""
    os.mknod(os.path.join(case, path), 0o666 | stat.S_IFCHR, os.makedev(1, 5))
    return path


def the_dev_zero(case, path):
    """The machine's own /dev/zero, for inputs only: reading it must be refused, not attempted."""
    return "/dev/zero"


def can_make_devices(scratch):
    try:
        os.mknod(os.path.join(scratch, "probe"), 0o666 | stat.S_IFCHR, os.makedev(1, 5))
        os.remove(os.path.join(scratch, "probe"))
        return True
    except OSError:
        return False


def make_symlink_loop(case, path):
    os.symlink(os.path.basename(path) + ".loop", os.path.join(case, path))
    os.symlink(os.path.basename(path), os.path.join(case, path + ".loop"))
    return path


def make_dangling_symlink(case, path):
    os.symlink("no-such-target", os.path.join(case, path))
    return path


def make_regular_file(case, path):
    with open(os.path.join(case, path), "w") as f:
        f.write("a file, not a folder\n")
    return path


def make_user_file(case, path):
    with open(os.path.join(case, path), "w") as f:
        f.write("a user's own file, not perch's\n")
    return path


def make_read_only(case, path):
    return os.path.join("ro", path)  # created by the row's ReadOnlyMount


OUTPUT_FILE_KINDS = {"directory": make_directory, "fifo": make_fifo, "dev_zero": make_dev_zero,
                     "symlink_loop": make_symlink_loop, "dangling_symlink": make_dangling_symlink,
                     "user_file": make_user_file, "read_only": make_read_only}
INPUT_KINDS = {"directory": make_directory, "fifo": make_fifo, "dev_zero": make_dev_zero,
               "/dev/zero": the_dev_zero, "symlink_loop": make_symlink_loop,
               "dangling_symlink": make_dangling_symlink}
OUTPUT_DIR_KINDS = {"regular_file": make_regular_file, "fifo": make_fifo, "dev_zero": make_dev_zero,
                    "symlink_loop": make_symlink_loop, "dangling_symlink": make_dangling_symlink,
                    "read_only": make_read_only}


def with_cases_file(case, hostile):
    """A study whose cases_file is the hostile path."""
    target = hostile if os.path.isabs(hostile) else os.path.join(case, hostile)
    with open(os.path.join(case, "cf.yaml"), "w") as f:
        f.write(STUDY.replace("name: hostile", "name: hostile_cf") + f"cases_file: {target}\n")
    return "cf.yaml"


def in_run_file(name):
    """The hostile path replaces a file of the finished run folder `run/`, which is then resumed."""
    def place(case, make):
        os.remove(os.path.join(case, "run", name))
        return make(case, os.path.join("run", name))
    return place


# (label, argv builder taking the hostile argument, kinds, placement). The builder gets H, the
# argument made by the kind; `placement` makes H (default: a fresh name in the case folder).
SAMPLES = ["--threads", "1"]
INPUT_ROWS = [
    ("validate STUDY", lambda h: ["validate", h]),
    ("cases STUDY", lambda h: ["cases", h, "--out", "o", "--quiet"]),
    ("simulate STUDY", lambda h: ["simulate", h, "--out", "o.csv"]),
    ("mc STUDY", lambda h: ["mc", h, "--out", "o", "--quiet", *SAMPLES]),
    ("sweep STUDY", lambda h: ["sweep", h, "--out", "o", "--quiet", "--no-report", *SAMPLES]),
    ("sensitivity STUDY", lambda h: ["sensitivity", h, "--out", "o", "--mc-samples", "0", *SAMPLES]),
    ("rare STUDY", lambda h: ["rare", h, "--controller", "GTC", "--samples", "8", *SAMPLES]),
    ("ablate STUDY", lambda h: ["ablate", h, "--controller", "GTC", "--samples", "8", "--out", "o", "--quiet", *SAMPLES]),
    ("tune STUDY", lambda h: ["tune", h, "--controller", "GTC", "--out", "o", "--quiet", "--no-report", *SAMPLES]),
    ("gate STUDY", lambda h: ["gate", h, "--baseline", "base.json", *SAMPLES]),
    ("gate --baseline", lambda h: ["gate", "study.yaml", "--baseline", h, *SAMPLES]),
    ("replay PATH", lambda h: ["replay", h, "--sample", "0", "--out", "o.csv"]),
    ("report DIR", lambda h: ["report", h, "--quiet"]),
    ("merge SHARD", lambda h: ["merge", h, "s2", "--out", "o"]),
]
OUTPUT_FILE_ROWS = [
    ("simulate --out", lambda h: ["simulate", "study.yaml", "--out", h]),
    ("replay --out", lambda h: ["replay", "run", "--sample", "0", "--controller", "GTC", "--out", h]),
    ("replay --records", lambda h: ["replay", "run", "--sample", "0", "--out", "o.csv", "--records", h]),
    ("gate --update-baseline", lambda h: ["gate", "study.yaml", "--update-baseline", h, *SAMPLES]),
    ("gate --report", lambda h: ["gate", "study.yaml", "--baseline", "base.json", "--report", h, *SAMPLES]),
]
OUTPUT_DIR_ROWS = [
    ("cases --out", lambda h: ["cases", "study.yaml", "--out", h, "--quiet"]),
    ("mc --out", lambda h: ["mc", "study.yaml", "--out", h, "--quiet", *SAMPLES]),
    ("sweep --out", lambda h: ["sweep", "sweep.yaml", "--out", h, "--quiet", "--no-report", *SAMPLES]),
    ("sensitivity --out", lambda h: ["sensitivity", "study.yaml", "--out", h, "--mc-samples", "0", *SAMPLES]),
    ("rare --out", lambda h: ["rare", "study.yaml", "--controller", "GTC", "--samples", "8", "--out", h, *SAMPLES]),
    ("merge --out", lambda h: ["merge", "s1", "s2", "--out", h]),
    ("ablate --out", lambda h: ["ablate", "study.yaml", "--controller", "GTC", "--samples", "8", "--out", h, "--quiet",
                                *SAMPLES]),
    ("tune --out", lambda h: ["tune", "study.yaml", "--controller", "GTC", "--out", h, "--quiet", "--no-report",
                              *SAMPLES]),
]
# An input of the same command given as its output (named path: what stderr must mention).
SELF_ROWS = [
    ("gate --report onto --baseline", ["gate", "study.yaml", "--baseline", "base.json", "--report", "base.json",
                                       *SAMPLES], "base.json"),
    ("gate --update-baseline onto the study", ["gate", "study.yaml", "--update-baseline", "study.yaml", *SAMPLES],
     "study.yaml"),
    ("merge --out onto a shard", ["merge", "s1", "s2", "--out", "s1", "--force"], "s1"),
    ("merge --out holding the shards", ["merge", "s1", "s2", "--out", ".", "--force"], "s1"),
    ("simulate --out onto the study", ["simulate", "study.yaml", "--out", "study.yaml"], "study.yaml"),
    ("replay --out onto its records", ["replay", "run", "--sample", "0", "--controller", "GTC", "--out",
                                       "run/records.csv"], "records.csv"),
    ("replay --records onto its records", ["replay", "run", "--sample", "0", "--out", "o.csv", "--records",
                                           "run/records.csv", "--force"], "records.csv"),
    ("cases --out into a finished mc folder", ["cases", "study.yaml", "--out", "run", "--quiet"], "run"),
    ("sweep --out into a finished mc folder", ["sweep", "sweep.yaml", "--out", "run", "--quiet", "--no-report",
                                               *SAMPLES], "run"),
    ("sensitivity --out into a finished mc folder", ["sensitivity", "study.yaml", "--out", "run", "--mc-samples", "0",
                                                     *SAMPLES], "run"),
    ("mc --out into a finished mc folder", ["mc", "study.yaml", "--out", "run", "--quiet", *SAMPLES], "run"),
    ("ablate --out into a finished mc folder", ["ablate", "study.yaml", "--controller", "GTC", "--samples", "8", "--out",
                                                "run", "--quiet", *SAMPLES], "run"),
    ("tune --out into a finished mc folder", ["tune", "study.yaml", "--controller", "GTC", "--out", "run", "--quiet",
                                              "--no-report", *SAMPLES], "run"),
    ("mc --resume --force", ["mc", "study.yaml", "--out", "run", "--resume", "--force", "--quiet", *SAMPLES], "--force"),
    ("mc --out empty", ["mc", "study.yaml", "--out", "", "--quiet", *SAMPLES], "--out"),
]


# Every writing command against every kind of input it reads: a study whose cases_file is
# data/cases.csv, and a baseline data/base.json. The folder data/ holding them as --out (with
# --force), and each input file as an output file (with --force). (label, argv builder taking the
# output path, the inputs the command reads.)
DATA_STUDY, DATA_SWEEP, DATA_CASES, DATA_BASE = "outer.yaml", "outer_sweep.yaml", "data/cases.csv", "data/base.json"
READS = [DATA_STUDY, DATA_CASES]
INPUT_DIR_ROWS = [
    ("cases --out", lambda o: ["cases", DATA_STUDY, "--out", o, "--quiet", "--force"]),
    ("mc --out", lambda o: ["mc", DATA_STUDY, "--out", o, "--quiet", "--force", *SAMPLES]),
    ("sweep --out", lambda o: ["sweep", DATA_SWEEP, "--out", o, "--quiet", "--no-report", "--force", *SAMPLES]),
    ("sensitivity --out", lambda o: ["sensitivity", DATA_STUDY, "--out", o, "--mc-samples", "0", "--force", *SAMPLES]),
    ("rare --out", lambda o: ["rare", DATA_STUDY, "--controller", "GTC", "--samples", "8", "--out", o, "--force",
                              *SAMPLES]),
    ("ablate --out", lambda o: ["ablate", DATA_STUDY, "--controller", "GTC", "--samples", "8", "--out", o, "--quiet",
                                "--force", *SAMPLES]),
    ("tune --out", lambda o: ["tune", DATA_STUDY, "--controller", "GTC", "--out", o, "--quiet", "--no-report",
                              "--force", *SAMPLES]),
]
INPUT_FILE_ROWS = [
    ("simulate --out", lambda o: ["simulate", DATA_STUDY, "--out", o, "--force"], READS),
    ("replay STUDY --out", lambda o: ["replay", DATA_STUDY, "--sample", "0", "--controller", "GTC", "--out", o,
                                      "--force"], READS),
    ("replay --records", lambda o: ["replay", DATA_STUDY, "--sample", "0", "--out", "o.csv", "--records", o,
                                    "--force"], READS),
    ("gate --report", lambda o: ["gate", DATA_STUDY, "--baseline", DATA_BASE, "--report", o, "--force", *SAMPLES],
     READS + [DATA_BASE]),
    ("gate --update-baseline", lambda o: ["gate", DATA_STUDY, "--update-baseline", o, "--force", *SAMPLES], READS),
]


def check_inputs_never_written(fixture, scratch):
    for label, build in INPUT_DIR_ROWS:
        check_case(fixture, scratch, label, "the folder of its inputs", build("data"), named="data")
    for label, build, reads in INPUT_FILE_ROWS:
        for path in reads:
            check_case(fixture, scratch, label, f"its input {path}", build(path), named=os.path.basename(path))


def check_report_through_symlink(fixture, scratch):
    """perch report of a folder whose figures/figures.log is a symlink to a user's file."""
    if FILTER and FILTER not in "report through a symlink":
        return
    case = os.path.join(scratch, "case")
    if os.path.exists(case):
        shutil.rmtree(case)
    shutil.copytree(fixture, case, symlinks=True)
    first = run(["report", "run", "--quiet"], case, timeout=300)  # figures.log is now perch's, listed
    log = os.path.join(case, "run", "figures", "figures.log")
    if first.returncode != 0 or not os.path.isfile(log):
        fail(f"report through a symlink: the first report failed (exit {first.returncode}): {first.stderr[-300:]}")
        return
    os.remove(log)
    os.symlink("../../user.txt", log)
    before = fingerprint(case)
    checked.append("report through a symlink")
    r = run(["report", "run", "--quiet"], case, timeout=300)
    with open(os.path.join(case, "user.txt")) as f:
        if f.read() != "a file perch did not write\n":
            fail(f"report through a symlink: perch report wrote through run/figures/figures.log (exit {r.returncode})")
    if os.path.islink(log) and r.returncode == 0:
        fail("report through a symlink: exit 0 but figures/figures.log is still the planted symlink")
    changed = [k for k in set(before) | set(fingerprint(case)) if not k.startswith("run/") and
               before.get(k) != fingerprint(case).get(k)]
    if changed:
        fail(f"report through a symlink: changed {sorted(changed)[:8]} outside the run folder")


def check_case(fixture, scratch, label, kind, build, named=None, placement=None, make=None, mount=False):
    if FILTER and FILTER not in f"{label} [{kind}]":
        return
    case = os.path.join(scratch, "case")
    if os.path.exists(case):
        shutil.rmtree(case)
    shutil.copytree(fixture, case, symlinks=True)
    mount_guard = ReadOnlyMount(os.path.join(case, "ro")) if mount else None
    try:
        if mount_guard is not None:
            mount_guard.__enter__()
            if not mount_guard.mounted:
                print(f"skip: {label} [{kind}]: no read-only mount can be made here")
                return
        hostile = None
        if make is make_dev_zero and not DEVICES:
            print(f"skip: {label} [{kind}]: no device node can be made here")
            return
        if make is not None:
            hostile = placement(case, make) if placement is not None else make(case, "hostile")
        args = build(hostile) if hostile is not None else build
        checked.append(label)
        before = fingerprint(case)
        where = f"{label} [{kind}]: perch {' '.join(args)}"
        try:
            r = run(args, case)
        except subprocess.TimeoutExpired:
            fail(f"{where}: no answer within {TIMEOUT_S} s")
            return
        if r.returncode not in (2, 3):
            fail(f"{where}: exit {r.returncode}, expected 2 or 3; stderr: {r.stderr.strip()[-300:]}")
        want = named if named is not None else os.path.basename(hostile)
        if want not in r.stderr:
            fail(f"{where}: stderr does not name {want!r}: {r.stderr.strip()[-300:]}")
        after = fingerprint(case)
        if after != before:
            changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
            fail(f"{where}: changed {changed[:8]}")
    finally:
        if mount_guard is not None:
            mount_guard.__exit__(None, None, None)


def main():
    scratch = tempfile.mkdtemp(prefix="perch_hostile_paths_")
    fixture = os.path.join(scratch, "fixture")
    os.makedirs(fixture)
    global DEVICES
    DEVICES = can_make_devices(scratch)
    try:
        build_fixture(fixture)
        for label, build in INPUT_ROWS:
            for kind, make in INPUT_KINDS.items():
                check_case(fixture, scratch, label, kind, build, make=make)
        for kind, make in INPUT_KINDS.items():
            if make is the_dev_zero:
                continue  # these rows place the hostile file at a path: the device node row does
            check_case(fixture, scratch, "mc STUDY with cases_file", kind, lambda h: ["mc", h, "--out", "o",
                       "--quiet", *SAMPLES], placement=lambda case, mk: with_cases_file(case, mk(case, "cases.csv")),
                       make=make, named="cases.csv")
            for name in ("records.chunks", "study.resolved.yaml"):
                check_case(fixture, scratch, f"mc --resume with {name}", kind,
                           lambda h: ["mc", "study.yaml", "--out", "run", "--resume", "--quiet", *SAMPLES],
                           placement=in_run_file(name), make=make, named=name)
        for label, build in OUTPUT_FILE_ROWS:
            for kind, make in OUTPUT_FILE_KINDS.items():
                check_case(fixture, scratch, label, kind, build, make=make, mount=kind == "read_only")
        for label, build in OUTPUT_DIR_ROWS:
            for kind, make in OUTPUT_DIR_KINDS.items():
                check_case(fixture, scratch, label, kind, build, make=make, mount=kind == "read_only")
        for label, args, named in SELF_ROWS:
            check_case(fixture, scratch, label, "input as output", args, named=named)
        check_inputs_never_written(fixture, scratch)
        check_report_through_symlink(fixture, scratch)
    finally:
        subprocess.run(["umount", os.path.join(scratch, "case", "ro")], capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)
    if failures:
        print(f"{len(failures)} hostile-path case(s) failed", file=sys.stderr)
        return 1
    if not checked:
        print("no case matched the filter", file=sys.stderr)
        return 1
    print(f"every hostile path was refused, named, and left every file as it was ({len(checked)} cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
