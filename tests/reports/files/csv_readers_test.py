#!/usr/bin/python3
"""Every CSV perch writes reads with the three common readers and no other arguments
(reports/forms/table_schema.h): pandas.read_csv(path), csv.DictReader(file) and
numpy.genfromtxt(path, names=True, delimiter=','), each giving exactly the column names of the
file's Table Schema sidecar (records.csv -> records.schema.json), which the folder's manifest
(.perch-files) lists. Also, for `perch mc --records`: records.csv.zst (one zstd frame per chunk)
reads with pandas and python3-zstandard as one stream and decompresses to records.csv byte for
byte; failing_records.csv is records.csv's rows with success = 0; none writes no records; the four
summary.json files are identical (the statistics do not depend on what the records keep); and
--resume and --shard refuse the formats that do not keep every row, saying what to do.

Covers: mc (csv with its report: traces/, paper/; csv.zst; failures; none), a shard merge of
csv.zst shards, cases, a uniform sweep, simulate --out, replay --out and --records, rare --out; and
mc (with its report), simulate and replay of a study whose controllers have memory, whose files end
in the controller_<state> columns (none for GTC, which has no memory).
Uses Debian's python3-pandas, python3-numpy and python3-zstandard.

Usage: csv_readers_test.py PERCH_BINARY SOURCE_DIR
"""
import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pandas as pd
import zstandard

PERCH = os.path.realpath(sys.argv[1])
SOURCE = os.path.realpath(sys.argv[2])
MC = os.path.join(SOURCE, "configs", "paper_mc.yaml")
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def perch(*args, expect=0):
    run = subprocess.run([PERCH, *args], capture_output=True, text=True, timeout=300)
    if run.returncode != expect:
        fail(f"perch {' '.join(args)} exited {run.returncode}, expected {expect}: {run.stderr.strip()[-400:]}")
    return run


def sidecar(path):
    base = re.sub(r"\.csv(\.zst)?$", "", path)
    return base + ".schema.json"


def schema_names(path):
    """The field names of the file's sidecar, after checking it is a Table Schema with units."""
    side = sidecar(path)
    if not os.path.exists(side):
        fail(f"{path}: no sidecar {os.path.basename(side)}")
        return None
    with open(side) as f:
        schema = json.load(f)
    for key in ("$schema", "fields", "perch_schema_version"):
        if key not in schema:
            fail(f"{side}: no {key}")
    for field in schema.get("fields", []):
        if not {"name", "type", "description"} <= field.keys():
            fail(f"{side}: field {field} lacks name, type or description")
        if field.get("type") not in ("integer", "number", "string"):
            fail(f"{side}: field {field.get('name')} has type {field.get('type')}")
        if field["name"].endswith(("_mps", "_rad", "_s", "_m")) and "unit" not in field:
            fail(f"{side}: field {field['name']} has no unit")
    return [field["name"] for field in schema.get("fields", [])]


def check_plain(path):
    names = schema_names(path)
    with open(path, newline="") as f:
        first = f.readline().rstrip("\n")
    if first.startswith("#"):
        fail(f"{path}: starts with a '#' line")
    frame = pd.read_csv(path)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = reader.fieldnames
    table = np.genfromtxt(path, names=True, delimiter=",")
    if names is not None:
        if list(frame.columns) != names:
            fail(f"{path}: pandas columns {list(frame.columns)[:4]}... differ from the sidecar's")
        if header != names:
            fail(f"{path}: csv.DictReader fieldnames differ from the sidecar's")
        if list(table.dtype.names) != names:
            fail(f"{path}: numpy.genfromtxt names {table.dtype.names[:4]}... differ from the sidecar's")
    if not (len(frame) == len(rows) == table.size):
        fail(f"{path}: {len(frame)} pandas rows, {len(rows)} DictReader rows, {table.size} genfromtxt rows")
    if len(rows) == 0:
        fail(f"{path}: no rows")
    return len(rows)


def check_manifest(folder):
    """Every CSV under `folder` and its sidecar are listed in the folder's manifest."""
    with open(os.path.join(folder, ".perch-files")) as f:
        listed = {line.strip() for line in f if line.strip() and not line.startswith("#")}
    for root, _, files in os.walk(folder):
        for name in files:
            if name.endswith((".csv", ".csv.zst")):
                rel = os.path.relpath(os.path.join(root, name), folder)
                for entry in (rel, os.path.relpath(sidecar(os.path.join(root, name)), folder)):
                    if entry not in listed:
                        fail(f"{folder}/.perch-files does not list {entry}")


def zst_text(path):
    with open(path, "rb") as f:
        reader = zstandard.ZstdDecompressor().stream_reader(f, read_across_frames=True)
        return io.TextIOWrapper(reader, encoding="utf-8", newline="").read()


def main():
    work = tempfile.mkdtemp(prefix="perch_csv_readers.")
    try:
        run_all(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} failure(s)", file=sys.stderr)
        sys.exit(1)
    print("PASS")


def run_all(work):
    out = lambda name: os.path.join(work, name)
    for fmt in ("csv", "csv.zst", "failures", "none"):
        extra = [] if fmt == "csv" else ["--no-report"]
        perch("mc", MC, "--samples", "300", "--threads", "2", "--quiet", "--records", fmt, "--out", out(fmt), *extra)
    # Every format: the same statistics.
    with open(os.path.join(out("csv"), "summary.json")) as f:
        reference = f.read()
    for fmt in ("csv.zst", "failures", "none"):
        with open(os.path.join(out(fmt), "summary.json")) as f:
            if f.read() != reference:
                fail(f"summary.json with --records {fmt} differs from --records csv's")
    records = os.path.join(out("csv"), "records.csv")
    with open(records, newline="") as f:
        plain = f.read()
    compressed = os.path.join(out("csv.zst"), "records.csv.zst")
    if zst_text(compressed) != plain:
        fail("records.csv.zst does not decompress to records.csv")
    if not pd.read_csv(compressed).equals(pd.read_csv(records)):
        fail("pandas.read_csv(records.csv.zst) differs from pandas.read_csv(records.csv)")
    if schema_names(compressed) != schema_names(records):
        fail("the sidecars of records.csv.zst and records.csv differ")
    lines = plain.splitlines(keepends=True)
    success = lines[0].rstrip("\n").split(",").index("success")
    failing = lines[0] + "".join(line for line in lines[1:] if line.split(",")[success] == "0")
    with open(os.path.join(out("failures"), "failing_records.csv"), newline="") as f:
        if f.read() != failing:
            fail("failing_records.csv is not records.csv's rows with success = 0")
    for name in ("records.csv", "records.csv.zst", "failing_records.csv", "records.schema.json"):
        if os.path.exists(os.path.join(out("none"), name)):
            fail(f"--records none wrote {name}")
    # Formats without every row: no resume, no shard.
    for option in (["--resume"], ["--shard", "1/2"]):
        run = perch("mc", MC, "--samples", "300", "--quiet", "--no-report", "--records", "failures",
                    "--out", out("refused"), *option, expect=2)
        if "csv.zst" not in run.stderr:
            fail(f"{option[0]} with --records failures: the message does not say what to do: {run.stderr.strip()}")
    # csv.zst shards merge into the single run's records, decompressed (the frames follow the shards' chunks).
    for k in (1, 2):
        perch("mc", MC, "--samples", "300", "--threads", "1", "--quiet", "--records", "csv.zst",
              "--shard", f"{k}/2", "--out", out(f"shard{k}"))
    perch("merge", out("shard1"), out("shard2"), "--out", out("merged"))
    if zst_text(os.path.join(out("merged"), "records.csv.zst")) != plain:
        fail("merged records.csv.zst does not decompress to the single run's records.csv")

    cases = os.path.join(SOURCE, "configs", "paper_cases.yaml")
    perch("cases", cases, "--quiet", "--out", out("cases"))
    perch("simulate", cases, "--out", out("simulate/trace.csv"))
    perch("replay", out("csv"), "--sample", "3", "--out", out("replay/trace.csv"), "--records",
          out("replay/records.csv"))
    perch("rare", os.path.join(SOURCE, "configs", "rare_mod.yaml"), "--controller", "LQR", "--samples", "100",
          "--threads", "2", "--out", out("rare"))
    small = out("sweep.yaml")
    with open(os.path.join(SOURCE, "configs", "sweep_u0_z0.yaml")) as f:
        text = re.sub(r"points: [0-9]+", "points: 9", f.read())
    with open(small, "w") as f:
        f.write(re.sub(r"inner_samples: [0-9]+", "inner_samples: 2", text))
    perch("sweep", small, "--threads", "2", "--no-report", "--quiet", "--out", out("sweep"))

    # Controllers with memory (issue 27): records, report traces, simulate and replay end in controller_<state>.
    stateful = os.path.join(SOURCE, "tests", "configs", "stateful", "stateful_mc.yaml")
    perch("mc", stateful, "--samples", "100", "--threads", "2", "--quiet", "--out", out("stateful"))
    perch("simulate", stateful, "--case", "gust", "--controller", "Mod-DOB-500Hz",
          "--out", out("stateful_simulate/trace.csv"))
    perch("replay", out("stateful"), "--sample", "3", "--out", out("stateful_replay/trace.csv"), "--records",
          out("stateful_replay/records.csv"))
    for root, _, files in os.walk(work):
        for name in sorted(files):
            path = os.path.join(root, name)
            if not name.endswith(".csv") or not os.path.relpath(path, work).startswith("stateful"):
                continue
            names = schema_names(path) or []
            # The records, and the traces of the observer laws (GTC, the paper's open loop, plan.csv
            # and failures.csv, the failure modes, have no controller state).
            stateless = "DOB" not in name and name != "records.csv" and "stateful_simulate" not in path
            if [n for n in names if n.startswith("controller_")] != ([] if stateless else
                                                                    ["controller_observer_x_N", "controller_observer_z_N"]):
                fail(f"{path}: the controller state columns of its sidecar are {names[-3:]}")

    checked = []
    for root, _, files in os.walk(work):
        for name in sorted(files):
            path = os.path.join(root, name)
            if name.endswith(".csv"):
                check_plain(path)
                checked.append(os.path.relpath(path, work))
    for folder in ("csv", "csv.zst", "failures", "merged", "cases", "rare", "sweep"):
        check_manifest(out(folder))
    expected = ["csv/records.csv", "csv/traces", "csv/paper/plan.csv", "cases/cases.csv", "sweep/sweep_cells.csv",
                "sweep/records.csv", "simulate/trace.csv", "replay/trace", "replay/records.csv",
                "rare/records.csv", "failures/failing_records.csv", "stateful/records.csv", "stateful/traces",
                "stateful_simulate/trace.csv", "stateful_replay/trace", "stateful_replay/records.csv"]
    for prefix in expected:
        if not any(c.startswith(prefix) for c in checked):
            fail(f"no CSV {prefix}* was written, so it was not checked")
    print(f"{len(checked)} CSV files read by pandas, csv.DictReader and numpy.genfromtxt; records.csv.zst by pandas")


if __name__ == "__main__":
    main()
