#!/usr/bin/python3
"""perch sweep's memory bound and its answer to SIGTERM (sweeps/sweep_memory.h, issue 25 item 4).

  - a grid whose estimate cannot fit the machine (points: 4097 on two axes with many controllers,
    beyond any machine's available memory here: the estimate is scaled by the controllers) is refused
    at once with exit 2, the estimate in bytes and the machine's available memory in the message,
    before the output folder is made;
  - SIGTERM shortly after the start of a large sweep (2049 x 2049 points, one deterministic run each)
    ends it with exit 143 within 2 s (scaled by the load beyond the machine's cores), sweep.json saying "complete": false and leaving the maps out.

Usage: sweep_memory_test.py PERCH_BINARY SOURCE_DIR
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_checks import fail, finish  # noqa: E402


def study(path, points, controllers):
    names = "".join(f"  - {{name: C{k}, type: gtc}}\n" for k in range(controllers))
    with open(path, "w") as f:
        f.write("name: sweep_memory\n"
                "vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,\n"
                "          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}\n"
                "plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}\n"
                "controllers:\n" + names +
                "sweep:\n"
                f"  axes: [{{target: u0_mps, min: -0.3, max: 0.3, points: {points}}},\n"
                f"         {{target: w0_mps, min: -0.6, max: 0.6, points: {points}}}]\n")


def available_bytes():
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    return 0


def test_refused_up_front(work):
    # 4097^2 points x (64 + 192 k) bytes: enough controllers to pass the machine's available memory.
    controllers = max(1, available_bytes() // (4097 * 4097 * 192) + 2)
    path = os.path.join(work, "huge.yaml")
    study(path, 4097, controllers)
    out = os.path.join(work, "huge_out")
    start = time.monotonic()
    run = subprocess.run([PERCH, "sweep", path, "--quiet", "--no-report", "--out", out], capture_output=True,
                         text=True, timeout=60)
    elapsed = time.monotonic() - start
    if run.returncode != 2:
        fail(f"a grid too large for the machine exited {run.returncode}, expected 2: {run.stderr[-400:]}")
    if not re.search(r"needs about [0-9.]+ GiB \([0-9]+ bytes\) of memory", run.stderr):
        fail(f"the refusal does not give the estimate in bytes: {run.stderr[-400:]}")
    if "machine's available memory (MemAvailable)" not in run.stderr:
        fail(f"the refusal does not name the machine's available memory: {run.stderr[-400:]}")
    if "bad_alloc" in run.stderr or "internal error" in run.stderr:
        fail(f"the refusal is an internal error: {run.stderr[-400:]}")
    if os.path.exists(out):
        fail("a refused sweep made its output folder")
    if elapsed > 5:
        fail(f"the refusal took {elapsed:.1f} s")


def test_sigterm_is_answered_at_once(work):
    path = os.path.join(work, "large.yaml")
    study(path, 2049, 1)
    out = os.path.join(work, "large_out")
    process = subprocess.Popen([PERCH, "sweep", path, "--quiet", "--no-report", "--threads", "2", "--out", out],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    records = os.path.join(out, "records.csv")
    for _ in range(200):  # the sweep is running once its records file is there
        if os.path.exists(records) and os.path.getsize(records) > 0:
            break
        time.sleep(0.05)
    time.sleep(0.3)
    sent = time.monotonic()
    process.send_signal(signal.SIGTERM)
    try:
        code = process.wait(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        fail("a large sweep under SIGTERM did not stop within 30 s")
        return
    latency = time.monotonic() - sent
    # 2 s on a machine with a core to spare; on one loaded beyond its cores (other builds beside
    # the suite) the same work gets a share of a core, so the bound scales with the load.
    bound = 2.0 * max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))
    print(f"SIGTERM to exit: {latency:.2f} s (bound {bound:.1f} s)")
    if code != 143:
        fail(f"a large sweep under SIGTERM exited {code}, expected 143: {process.stderr.read()[-300:]}")
    if latency > bound:
        fail(f"a large sweep took {latency:.2f} s to answer SIGTERM (at most {bound:.1f} s)")
    text = open(os.path.join(out, "sweep.json")).read() if os.path.exists(os.path.join(out, "sweep.json")) else ""
    if not re.search(r'"complete": ?false', text) or '"maps_left_out"' not in text:
        fail("the interrupted large sweep's sweep.json is missing, complete, or has its maps")


def main():
    with tempfile.TemporaryDirectory() as work:
        test_refused_up_front(work)
        test_sigterm_is_answered_at_once(work)
    return finish("ok")


if __name__ == "__main__":
    sys.exit(main())
