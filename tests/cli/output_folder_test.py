#!/usr/bin/python3
"""The output-folder rules of every writing command (reports/files/output_folder.h, issue 14 items 1-4, 6-8).

One case per class of defect; each checks the exit code, the message and that no pre-existing file
changed (a checksum of the folder before and after):
  - two writers into one folder: the second is refused at once (exit 3, naming pid and host), the
    records are not doubled; SIGTERM then ends the first with exit 143 and "complete": false;
  - merge S1 S2 --out S1 --force (and an --out inside or around a shard) leaves S1 byte-identical;
  - sweep, cases, sensitivity into a finished mc folder without --force: exit 2, nothing changed;
  - --force keeps a user's index.html and figures/x.png and removes perch's (the manifest), and a
    forced --no-report run leaves no stale report of the run before (issue 13);
  - a FIFO, a symlink or a device as output: refused, untouched;
  - an output that is an input (gate --report == --baseline, --update-baseline == the study,
    replay --out inside RUN_DIR): refused, the input unchanged;
  - --out "" and --resume --force: refused;
  - a single-file output that perch did not write needs --force;
  - the closing "wrote DIR/{...}" line names only files that are there (a shard's named summary.json
    and failures.csv, which perch merge writes).

Usage: output_folder_test.py PERCH_BINARY SOURCE_DIR
"""
import glob
import hashlib
import os
import re
import shutil
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import time

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
MC = os.path.join(SOURCE, "configs", "paper_mc.yaml")
CASES = os.path.join(SOURCE, "configs", "paper_cases.yaml")
SWEEP = os.path.join(SOURCE, "configs", "sweep_u0_z0.yaml")
GATE = os.path.join(SOURCE, "configs", "gate.yaml")
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def perch(*args, expect=None, mention=(), timeout=120):
    """perch ARGS; when `expect` is given, its exit code must be one of them and stderr name each of `mention`."""
    try:
        run = subprocess.run([PERCH, *args], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        fail(f"perch {' '.join(args)}: no exit within {timeout} s")
        return None
    codes = (expect,) if isinstance(expect, int) else expect
    if codes is not None and run.returncode not in codes:
        fail(f"perch {' '.join(args)} exited {run.returncode}, expected {codes}: {run.stderr.strip()[-400:]}")
    for word in mention:
        if word not in run.stderr:
            fail(f"perch {' '.join(args)}: stderr does not name {word!r}: {run.stderr.strip()[-400:]}")
    return run


def tree_digest(path):
    """Every entry under `path` (name, kind, link target or content hash): equal iff nothing changed."""
    items = []
    for root, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(dirs + files):
            full = os.path.join(root, name)
            st = os.lstat(full)
            if stat.S_ISLNK(st.st_mode):
                items.append((full, "link", os.readlink(full)))
            elif stat.S_ISREG(st.st_mode):
                with open(full, "rb") as f:
                    items.append((full, "file", hashlib.sha256(f.read()).hexdigest()))
            else:
                items.append((full, oct(stat.S_IFMT(st.st_mode)), ""))
    return items


def unchanged(path, before, what):
    if tree_digest(path) != before:
        fail(f"{what}: {path} changed")


def terminated_incomplete(process, what, results):
    """SIGTERM to a running `perch WHAT`: exit 143 and `results` saying "complete": false."""
    process.send_signal(signal.SIGTERM)
    try:
        code = process.wait(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        fail(f"{what} under SIGTERM did not stop within 60 s")
        return
    if code != 143:
        fail(f"{what} under SIGTERM exited {code}, expected 143: {process.stderr.read()[-300:]}")
    elif not os.path.exists(results) or not re.search(r'"complete": ?false', open(results).read()):
        fail(f"{what} under SIGTERM: {results} missing or not \"complete\": false")


def mc(out, *extra, samples="64"):
    return perch("mc", MC, "--samples", samples, "--threads", "2", "--quiet", "--no-report", "--out", out, *extra,
                 expect=0)


def test_two_writers_and_sigterm(work):
    out = os.path.join(work, "busy")
    first = subprocess.Popen([PERCH, "mc", MC, "--samples", "2000000", "--threads", "1", "--quiet", "--no-report",
                              "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    chunks = os.path.join(out, "records.chunks")
    for _ in range(3000):
        if os.path.exists(chunks) and "chunk " in open(chunks).read():
            break
        time.sleep(0.01)
    second = perch("mc", MC, "--samples", "2000000", "--threads", "1", "--quiet", "--no-report", "--out", out,
                   "--resume", expect=3, mention=(str(first.pid), socket.gethostname()), timeout=20)
    for other in (["sweep", SWEEP, "--out", out, "--force"], ["cases", CASES, "--out", out, "--force"]):
        perch(*other, expect=3, mention=(str(first.pid),), timeout=20)
    terminated_incomplete(first, "mc", os.path.join(out, "summary.json"))
    seen = set()
    with open(os.path.join(out, "records.csv")) as f:
        for line in f:
            if line[0].isdigit():
                key = tuple(line.split(",")[:2])
                if key in seen:
                    fail(f"two writers: record {key} written twice")
                    break
                seen.add(key)


def test_sweep_sigterm(work):
    out = os.path.join(work, "sweep_term")
    run = subprocess.Popen([PERCH, "sweep", SWEEP, "--threads", "1", "--quiet", "--no-report", "--out", out],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    terminated_incomplete(run, "sweep", os.path.join(out, "sweep.json"))


def test_killed_sweep_over_an_old_sweep(work):
    """--force removes the old sweep's files before the new sweep writes anything: a kill leaves no
    old sweep.json ("complete": true) beside new partial records. The old folder has no manifest
    (a perch before it): its fixed names count as perch's, the user's file stays."""
    out = os.path.join(work, "old_sweep")
    os.makedirs(out)
    for name, text in (("sweep.json", '{"complete": true}\n'), ("records.csv", "old\n"), ("mine.txt", "mine\n")):
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    run = subprocess.Popen([PERCH, "sweep", SWEEP, "--threads", "1", "--quiet", "--no-report", "--out", out,
                            "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    run.kill()
    run.wait()
    if os.path.exists(os.path.join(out, "sweep.json")):
        fail("a killed sweep --force over an old sweep left the old sweep.json")
    if not os.path.exists(os.path.join(out, "mine.txt")):
        fail("sweep --force over an old sweep removed the user's mine.txt")


def test_merge_onto_a_shard(work):
    s1, s2 = os.path.join(work, "shards", "s1"), os.path.join(work, "shards", "s2")
    mc(s1, "--shard", "1/2")
    mc(s2, "--shard", "2/2")
    before = tree_digest(os.path.join(work, "shards"))
    for out in (s1, os.path.join(s1, "inner"), os.path.join(work, "shards")):
        perch("merge", s1, s2, "--out", out, "--force", "--quiet", expect=2, mention=(s1,))
        unchanged(os.path.join(work, "shards"), before, f"merge --out {out} --force")
    merged = os.path.join(work, "merged")
    perch("merge", s1, s2, "--out", merged, "--quiet", expect=0)
    # A damaged shard is found before --force touches the folder of an earlier merge.
    bad = os.path.join(work, "s2_damaged")
    shutil.copytree(s2, bad)
    with open(os.path.join(bad, "records.csv"), "r+b") as f:
        f.seek(-8, os.SEEK_END)
        f.write(b"9" if f.read(1) != b"9" else b"8")
    merged_before = tree_digest(merged)
    perch("merge", s1, bad, "--out", merged, "--force", "--quiet", expect=2, mention=(bad,))
    unchanged(merged, merged_before, "merge --force with a damaged shard")


def test_other_commands_into_a_finished_mc_folder(work):
    out = os.path.join(work, "finished")
    mc(out)
    before = tree_digest(out)
    perch("sweep", SWEEP, "--out", out, "--quiet", "--no-report", expect=2, mention=(out, "--force"))
    perch("cases", CASES, "--out", out, "--quiet", expect=2, mention=(out, "--force"))
    perch("sensitivity", MC, "--mc-samples", "0", "--out", out, expect=2, mention=(out, "--force"))
    perch("rare", os.path.join(SOURCE, "configs", "rare_mod.yaml"), "--controller", "LQR", "--samples", "10",
          "--out", out, expect=2, mention=(out,))
    unchanged(out, before, "a second command into a finished mc folder")


def test_force_keeps_the_users_files(work):
    out = os.path.join(work, "mine")
    os.makedirs(os.path.join(out, "figures"))
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("<p>my notes</p>\n")
    with open(os.path.join(out, "figures", "x.png"), "wb") as f:
        f.write(b"not perch's")
    with open(os.path.join(out, "notes.txt"), "w") as f:
        f.write("mine\n")
    mine = {p: open(os.path.join(out, p), "rb").read() for p in ("index.html", "figures/x.png", "notes.txt")}
    mc(out, "--force")
    mc(out, "--force")
    for p, content in mine.items():
        path = os.path.join(out, p)
        if not os.path.exists(path) or open(path, "rb").read() != content:
            fail(f"--force removed or replaced the user's {p}")
    for p in ("records.csv", "summary.json", "study.resolved.yaml", ".perch-files"):
        if not os.path.exists(os.path.join(out, p)):
            fail(f"--force: {p} missing after the run")
    # A report, then a forced run without one: no stale report of the first run (issue 13).
    stale = os.path.join(work, "stale")
    perch("mc", MC, "--samples", "64", "--threads", "2", "--quiet", "--out", stale, expect=0, timeout=300)
    if not os.path.exists(os.path.join(stale, "index.html")):
        fail("mc with a report wrote no index.html")
    mc(stale, "--force")
    for p in ("index.html", "figures", "traces", "paper"):
        if os.path.exists(os.path.join(stale, p)):
            fail(f"mc --force --no-report kept the stale {p} of the run before")
    # `perch report` writes into the run folder through the manifest: a later --force removes it.
    perch("report", stale, "--quiet", expect=0, timeout=300)
    mc(stale, "--force")
    if os.path.exists(os.path.join(stale, "index.html")):
        fail("mc --force kept the index.html that `perch report` wrote")


def test_special_files_as_outputs(work):
    special = os.path.join(work, "special")
    os.makedirs(special)
    fifo = os.path.join(special, "fifo")
    os.mkfifo(fifo)
    target = os.path.join(special, "target.csv")
    with open(target, "w") as f:
        f.write("precious\n")
    link = os.path.join(special, "link.csv")
    os.symlink(target, link)
    loop = os.path.join(special, "loop")
    os.symlink(loop, loop)
    before = tree_digest(special)
    for path in (fifo, link, loop):
        perch("simulate", CASES, "--out", path, "--force", expect=2, mention=(path,), timeout=20)
        perch("replay", MC, "--sample", "1", "--controller", "GTC", "--out", path, "--force", expect=2,
              mention=(path,), timeout=20)
        perch("mc", MC, "--samples", "8", "--out", path, "--force", "--quiet", expect=2, mention=(path,), timeout=20)
        perch("gate", GATE, "--update-baseline", path, expect=2, mention=(path,), timeout=20)
    unchanged(special, before, "special files as outputs")
    if os.path.exists("/dev/full"):
        perch("simulate", CASES, "--out", "/dev/full", "--force", expect=2, mention=("/dev/full",), timeout=20)
        if not stat.S_ISCHR(os.lstat("/dev/full").st_mode):
            fail("/dev/full is no longer a device")


def test_resume_and_report_touch_nothing_they_refuse(work):
    """--resume reads only regular files (a FIFO records.chunks would hang it, a symlink lead out);
    `perch report` on a folder without results leaves no lock file in it."""
    run_dir = os.path.join(work, "resumed")
    mc(run_dir)
    os.remove(os.path.join(run_dir, "records.chunks"))
    os.mkfifo(os.path.join(run_dir, "records.chunks"))
    before = tree_digest(run_dir)
    perch("mc", MC, "--samples", "64", "--threads", "2", "--quiet", "--no-report", "--out", run_dir, "--resume",
          expect=2, mention=("records.chunks",), timeout=20)
    unchanged(run_dir, before, "--resume with a FIFO records.chunks")
    plain = os.path.join(work, "plain")
    os.makedirs(plain)
    with open(os.path.join(plain, "notes.txt"), "w") as f:
        f.write("mine\n")
    before = tree_digest(plain)
    perch("report", plain, expect=2, mention=(plain,), timeout=20)
    unchanged(plain, before, "report on a folder without results")


def test_output_onto_an_input(work):
    inputs = os.path.join(work, "inputs")
    os.makedirs(inputs)
    baseline = os.path.join(inputs, "gate.json")
    shutil.copy(os.path.join(SOURCE, "configs", "baselines", "gate.json"), baseline)
    study = os.path.join(inputs, "gate.yaml")
    shutil.copy(GATE, study)
    cases = os.path.join(inputs, "cases.yaml")
    shutil.copy(CASES, cases)
    before = tree_digest(inputs)
    perch("gate", study, "--baseline", baseline, "--report", baseline, expect=2, mention=(baseline,), timeout=20)
    perch("gate", study, "--update-baseline", study, expect=2, mention=(study,), timeout=20)
    perch("simulate", cases, "--out", cases, "--force", expect=2, mention=(cases,), timeout=20)
    unchanged(inputs, before, "output onto an input")
    run_dir = os.path.join(work, "replayed")
    mc(run_dir)
    run_before = tree_digest(run_dir)
    perch("replay", run_dir, "--sample", "1", "--out", os.path.join(run_dir, "records.csv"), "--force", expect=2,
          mention=(run_dir,), timeout=20)
    perch("replay", run_dir, "--sample", "1", "--out", os.path.join(work, "r.csv"), "--records",
          os.path.join(run_dir, "study.resolved.yaml"), "--force", expect=2, mention=(run_dir,), timeout=20)
    unchanged(run_dir, run_before, "replay onto its RUN_DIR")


def test_bad_option_values(work):
    for args in (["mc", MC, "--out", ""], ["sweep", SWEEP, "--out", ""], ["cases", CASES, "--out", ""],
                 ["sensitivity", MC, "--out", ""], ["simulate", CASES, "--out", ""],
                 ["replay", MC, "--sample", "1", "--out", ""], ["gate", GATE, "--report", ""],
                 ["rare", MC, "--controller", "GTC", "--out", ""]):
        perch(*args, expect=2, mention=("--out" if "--out" in args else "--report",), timeout=20)
    if os.path.exists(os.path.join(os.getcwd(), "perch-out")):
        fail('--out "" wrote the default perch-out folder')
    perch("mc", MC, "--samples", "8", "--out", os.path.join(work, "rf"), "--resume", "--force", expect=2,
          mention=("--resume", "--force"), timeout=20)
    if os.path.exists(os.path.join(work, "rf")):
        fail("--resume --force created its folder")


def test_single_files_perch_did_not_write(work):
    out = os.path.join(work, "single")
    os.makedirs(out)
    theirs = os.path.join(out, "theirs.csv")
    with open(theirs, "w") as f:
        f.write("a,b\n1,2\n")
    before = tree_digest(out)
    perch("simulate", CASES, "--out", theirs, expect=2, mention=(theirs, "--force"), timeout=20)
    unchanged(out, before, "simulate over a file perch did not write")
    perch("simulate", CASES, "--out", theirs, "--force", expect=0, timeout=20)
    mine = os.path.join(out, "trace.csv")
    perch("simulate", CASES, "--out", mine, expect=0, timeout=20)
    perch("simulate", CASES, "--out", mine, expect=0, timeout=20)  # perch's own: rewritable
    perch("simulate", CASES, "--out", out, expect=2, mention=(out,), timeout=20)


def wrote_files_exist(run, what):
    """Every file a `wrote DIR/{a,b,...}` line of `run`'s stdout names exists (globs match one or more)."""
    lines = [m for m in re.finditer(r"^wrote (\S+)/\{([^}]*)\}", run.stdout, re.M)] if run else []
    if not lines:
        fail(f"{what}: no 'wrote DIR/{{...}}' line in: {run.stdout[-300:] if run else ''}")
    for line in lines:
        for name in line.group(2).split(","):
            if not glob.glob(os.path.join(line.group(1), name)):
                fail(f"{what}: the wrote line names {name}, which is not in {line.group(1)}")


def test_wrote_line_names_what_is_there(work):
    folders = {name: os.path.join(work, "wrote", name) for name in ("mc", "s1", "s2", "merged")}
    base = ("mc", MC, "--samples", "64", "--threads", "2", "--no-report")
    wrote_files_exist(perch(*base, "--out", folders["mc"], expect=0), "mc")
    wrote_files_exist(perch(*base, "--shard", "1/2", "--out", folders["s1"], expect=0), "mc --shard 1/2")
    perch(*base, "--shard", "2/2", "--out", folders["s2"], "--quiet", expect=0)
    wrote_files_exist(perch("merge", folders["s1"], folders["s2"], "--out", folders["merged"], expect=0), "merge")


def main():
    work = tempfile.mkdtemp(prefix="perch_output_folder.")
    cwd = os.getcwd()
    os.chdir(work)
    try:
        for test in (test_bad_option_values, test_special_files_as_outputs, test_output_onto_an_input,
                     test_single_files_perch_did_not_write, test_resume_and_report_touch_nothing_they_refuse,
                     test_merge_onto_a_shard, test_wrote_line_names_what_is_there,
                     test_other_commands_into_a_finished_mc_folder, test_force_keeps_the_users_files,
                     test_two_writers_and_sigterm, test_sweep_sigterm, test_killed_sweep_over_an_old_sweep):
            n = len(failures)
            test(work)
            print(f"{test.__name__}: {'ok' if len(failures) == n else 'FAILED'}")
    finally:
        os.chdir(cwd)
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} failure(s)", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
