#!/usr/bin/python3
"""The Python module (python/) against the CLI: the same study gives the same records, bit for bit.

- run_mc's columns equal records.csv of `perch mc` on the same study, samples and seed (every column,
  numbers compared as bits), its summary equals summary.json, and 1 and 2 threads agree;
- run_cases equals cases.csv, simulate equals `perch simulate`'s trace, replay's trace and record
  equal `perch replay`'s and the mc folder's row;
- bad input raises perch.StudyError carrying perch's message; an unknown override is a TypeError;
- the GIL is released while running (a Python thread runs meanwhile), the progress callable sees
  every block, the columns are numpy arrays that own no copy, to_pandas gives the same values;
- a study whose controllers have memory (tests/configs/stateful/stateful_mc.yaml): run_mc's, simulate's
  and replay's columns end in the optional controller_<state> columns, equal to the CLI's files and
  their sidecars, empty (NaN) for the controller without memory;
- SIGINT during run_mc raises perch.Interrupted (a KeyboardInterrupt) whose .partial holds the
  finished samples, marked incomplete, each equal to the full run's rows.

Usage: perch_module_test.py BUILD_PYTHON_DIR PERCH_BINARY SOURCE_DIR
"""
import csv
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import unittest

PYTHON_DIR, PERCH, SOURCE = (os.path.realpath(p) for p in sys.argv[1:4])
sys.path.insert(0, PYTHON_DIR)
import numpy as np  # noqa: E402
import perch  # noqa: E402

STUDY = os.path.join(SOURCE, "configs", "paper_mc.yaml")
CASES = os.path.join(SOURCE, "configs", "paper_cases.yaml")
SAMPLES, SEED = 300, 11
STATEFUL = os.path.join(SOURCE, "tests", "configs", "stateful", "stateful_mc.yaml")
STATE_COLUMNS = ["controller_observer_x_N", "controller_observer_z_N"]


def cli(*args):
    run = subprocess.run([PERCH, *args], capture_output=True, text=True)
    if run.returncode != 0:
        raise AssertionError(f"perch {' '.join(args)} exited {run.returncode}: {run.stderr[-600:]}")
    return run


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def bits(x):
    return struct.pack("<d", float(x))


class ColumnsEqual:
    def assert_columns_equal_csv(self, columns, rows, label):
        """Each column against the CSV's cells: numbers bit for bit (empty cell = NaN)."""
        self.assertEqual(list(columns.keys()), list(rows[0].keys()), f"{label}: column names and order")
        for name, values in columns.items():
            self.assertEqual(len(values), len(rows), f"{label}: {name} length")
            kind = values.dtype.kind
            for i, (value, row) in enumerate(zip(values, rows)):
                cell = row[name]
                if kind == "f":
                    expected = float(cell) if cell != "" else math.nan
                    same = (math.isnan(expected) and math.isnan(value)) or bits(expected) == bits(value)
                    self.assertTrue(same, f"{label}: row {i} {name} = {value!r}, the CLI's {cell!r}")
                elif kind == "i":
                    self.assertEqual(int(cell), int(value), f"{label}: row {i} {name}")
                else:
                    self.assertEqual(cell, value, f"{label}: row {i} {name}")


class McParity(unittest.TestCase, ColumnsEqual):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="perch_python_test.")
        cls.out = os.path.join(cls.tmp, "mc")
        cli("mc", STUDY, "--samples", str(SAMPLES), "--seed", str(SEED), "--out", cls.out, "--quiet",
            "--no-report", "--threads", "2")
        cls.study = perch.load_study(STUDY, samples=SAMPLES, seed=SEED)
        cls.result = perch.run_mc(cls.study, threads=2, progress=False)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_records_equal_the_cli_records(self):
        rows = read_csv(os.path.join(self.out, "records.csv"))
        self.assertEqual(len(rows), SAMPLES * len(self.study.controllers))
        self.assert_columns_equal_csv(self.result, rows, "run_mc vs records.csv")

    def test_summary_equals_summary_json(self):
        import json
        with open(os.path.join(self.out, "summary.json")) as f:
            expected = json.load(f)
        self.assertEqual(self.result.summary, expected)
        self.assertTrue(self.result.summary["complete"])
        self.assertFalse(self.result.interrupted)
        self.assertEqual(self.result.samples_done, SAMPLES)

    def test_overrides_in_run_mc_equal_overrides_in_load_study(self):
        again = perch.run_mc(perch.load_study(STUDY), samples=SAMPLES, seed=SEED, threads=1, progress=False)
        for name, values in self.result.items():
            if values.dtype.kind == "f":
                self.assertEqual(values.tobytes(), again[name].tobytes(), f"{name}: 1 vs 2 threads")
            else:
                self.assertEqual(list(values), list(again[name]), f"{name}: 1 vs 2 threads")
        self.assertEqual(self.result.summary, again.summary)

    def test_columns_are_numpy_arrays_without_a_copy(self):
        u = self.result["d_u0_mps"]
        self.assertIsInstance(u, np.ndarray)
        self.assertEqual(u.dtype, np.float64)
        self.assertFalse(u.flags.owndata, "the array should view the module's vector, not own a copy")
        self.assertEqual(self.result["sample"].dtype, np.int64)
        self.assertEqual(self.result["controller"].dtype, object)
        frame = self.result.to_pandas()
        self.assertEqual(list(frame.columns), list(self.result.keys()))
        self.assertEqual(frame["d_u0_mps"].to_numpy().tobytes(), u.tobytes())
        self.assertEqual(self.result.rows, SAMPLES * len(self.study.controllers))

    def test_to_pandas_equals_pandas_read_csv_of_the_cli_records(self):
        """Issue 26 item 11: an empty text cell is NaN in both; with float_precision="round_trip"
        read_csv gives the same bits (its default parser does not, for some values)."""
        import pandas
        frame = self.result.to_pandas()
        read = pandas.read_csv(os.path.join(self.out, "records.csv"), float_precision="round_trip")
        self.assertTrue(frame["message"].isna().any(), "the records should hold an empty message")
        self.assertEqual(list(frame.dtypes), list(read.dtypes))
        self.assertTrue(frame.equals(read), "to_pandas() differs from pandas.read_csv(records.csv)")

    def test_replay_equals_the_folder_row_and_perch_replay(self):
        rows = read_csv(os.path.join(self.out, "records.csv"))
        failing = next(r for r in rows if r["success"] == "0")
        sample, name = int(failing["sample"]), failing["controller"]
        trace = perch.replay(self.out, sample, name)
        self.assertEqual(trace.controller, name)
        self.assert_columns_equal_csv(trace.record, [failing], "replay record vs records.csv")
        traces = perch.replay(self.out, sample)
        self.assertEqual(list(traces.keys()), self.study.controllers)
        out = os.path.join(self.tmp, "replay.csv")
        cli("replay", self.out, "--sample", str(sample), "--controller", name, "--out", out)
        self.assert_columns_equal_csv(trace, read_csv(out), "replay trace vs perch replay")
        self.assertEqual(trace.outcome["success"], 0)
        self.assertTrue(trace.outcome["verdict"].startswith("FAIL"), trace.outcome["verdict"])


class CasesAndSimulate(unittest.TestCase, ColumnsEqual):
    def test_run_cases_equals_cases_csv(self):
        with tempfile.TemporaryDirectory(prefix="perch_python_cases.") as out:
            cli("cases", CASES, "--out", out, "--quiet", "--force")
            rows = read_csv(os.path.join(out, "cases.csv"))
        self.assert_columns_equal_csv(perch.run_cases(perch.load_study(CASES)), rows, "run_cases vs cases.csv")

    def test_simulate_equals_perch_simulate(self):
        study = perch.load_study(CASES)
        case, controller = study.cases[1], study.controllers[-1]
        trace = perch.simulate(study, case, controller)
        with tempfile.TemporaryDirectory(prefix="perch_python_sim.") as folder:
            out = os.path.join(folder, "trace.csv")
            cli("simulate", CASES, "--case", case, "--controller", controller, "--out", out)
            rows = read_csv(out)
        self.assert_columns_equal_csv(trace, rows, "simulate vs perch simulate")
        self.assertEqual((trace.case, trace.controller), (case, controller))
        self.assertIn(trace.outcome["success"], (0, 1))
        self.assertTrue(trace.outcome["verdict"] == "pass" or trace.outcome["verdict"].startswith("FAIL"))
        nominal = perch.simulate(study)
        self.assertEqual((nominal.case, nominal.controller), ("nominal", study.controllers[0]))


class StatefulParity(unittest.TestCase, ColumnsEqual):
    """Issue 27: the states of a law with memory at the end of each run, and over a trace."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="perch_python_stateful.")
        cls.out = os.path.join(cls.tmp, "mc")
        cli("mc", STATEFUL, "--samples", "40", "--out", cls.out, "--quiet", "--no-report", "--threads", "2")
        cls.study = perch.load_study(STATEFUL, samples=40)
        cls.result = perch.run_mc(cls.study, threads=2, progress=False)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_records_end_in_the_state_columns_of_the_cli(self):
        import json
        import pandas
        self.assertEqual(list(self.result.keys())[-2:], STATE_COLUMNS)
        rows = read_csv(os.path.join(self.out, "records.csv"))
        self.assert_columns_equal_csv(self.result, rows, "run_mc vs records.csv (stateful)")
        frame = self.result.to_pandas()
        read = pandas.read_csv(os.path.join(self.out, "records.csv"), float_precision="round_trip")
        self.assertTrue(frame.equals(read), "to_pandas() differs from pandas.read_csv(records.csv)")
        stateless = frame[frame["controller"] == "GTC"][STATE_COLUMNS]
        stateful = frame[frame["controller"] != "GTC"][STATE_COLUMNS]
        self.assertTrue(stateless.isna().all().all(), "GTC has no memory: its state cells are empty")
        self.assertFalse(stateful.isna().any().any(), "every run of an observer law has its states")
        self.assertGreater(float(abs(stateful).to_numpy().max()), 0.0)
        with open(os.path.join(self.out, "records.schema.json")) as f:
            fields = {field["name"]: field for field in json.load(f)["fields"]}
        for name in STATE_COLUMNS:
            self.assertEqual((fields[name]["type"], fields[name]["unit"]), ("number", "N"))

    def test_simulate_and_replay_traces_carry_the_states(self):
        with tempfile.TemporaryDirectory(prefix="perch_python_stateful_sim.") as folder:
            for controller in ("GTC-DOB", "Mod-DOB-500Hz", "GTC"):
                trace = perch.simulate(self.study, "gust", controller)
                out = os.path.join(folder, controller + ".csv")
                cli("simulate", STATEFUL, "--case", "gust", "--controller", controller, "--out", out)
                self.assert_columns_equal_csv(trace, read_csv(out), f"simulate {controller} vs perch simulate")
                states = [name for name in trace.keys() if name.startswith("controller_")]
                self.assertEqual(states, [] if controller == "GTC" else STATE_COLUMNS, controller)
            rows = read_csv(os.path.join(self.out, "records.csv"))
            row = next(r for r in rows if r["controller"] == "Mod-DOB-500Hz" and r["sample"] == "7")
            replayed = perch.replay(self.out, 7, "Mod-DOB-500Hz")
            self.assert_columns_equal_csv(replayed.record, [row], "replay record vs records.csv (stateful)")
            out = os.path.join(folder, "replay.csv")
            cli("replay", self.out, "--sample", "7", "--controller", "Mod-DOB-500Hz", "--out", out)
            self.assert_columns_equal_csv(replayed, read_csv(out), "replay trace vs perch replay (stateful)")
            final = read_csv(out)[-1]
            for name in STATE_COLUMNS:
                self.assertEqual(bits(final[name]), bits(row[name]), f"the trace ends in the record's {name}")


class BadInput(unittest.TestCase):
    def test_an_invalid_study_raises_study_error_with_perchs_message(self):
        path = os.path.join(SOURCE, "tests", "configs", "hostile", "negative_mass.yaml")
        with self.assertRaises(perch.StudyError) as raised:
            perch.load_study(path)
        self.assertIsInstance(raised.exception, ValueError)
        message = str(raised.exception)
        self.assertIn("negative_mass.yaml", message)
        self.assertIn("Violated constraint", message)
        cli_message = subprocess.run([PERCH, "validate", path], capture_output=True, text=True).stderr
        self.assertIn(message, cli_message, "the same message as the CLI's")

    def test_overrides_are_validated(self):
        with self.assertRaises(perch.StudyError) as raised:
            perch.load_study(STUDY, samples=0)
        self.assertIn("samples", str(raised.exception))
        with self.assertRaises(TypeError) as raised:
            perch.load_study(STUDY, sample=10)
        self.assertIn("sample", str(raised.exception))
        with self.assertRaises(perch.StudyError):
            perch.load_study(CASES, samples=10)  # no monte_carlo.perturbations, as perch mc --samples

    def test_unknown_names_and_indices(self):
        study = perch.load_study(CASES)
        with self.assertRaises(perch.StudyError) as raised:
            perch.simulate(study, "no-such-case")
        self.assertIn("no-such-case", str(raised.exception))
        with self.assertRaises(perch.StudyError) as raised:
            perch.simulate(study, None, "NoSuchController")
        self.assertIn("Expected one of", str(raised.exception))
        with self.assertRaises(perch.StudyError):
            perch.replay(os.path.join(SOURCE, "no", "such", "folder"), 0)
        with self.assertRaises(perch.StudyError):
            perch.replay(STUDY, 10 ** 9)
        with self.assertRaises(perch.StudyError):
            perch.load_study(os.path.join(SOURCE, "no_such_study.yaml"))


class StudiesFromCode(unittest.TestCase):
    """set= is the CLI's --set, to the byte of the resolved study; from_dict(to_dict()) is the same study."""

    def test_set_equals_the_cli_set(self):
        study = perch.load_study(STUDY, set={"controllers.Mod.position_gain_Npm": 9.1, "monte_carlo.samples": 500,
                                             "monte_carlo.perturbations.u0_mps": "!Uniform {min: -0.2, max: 0.2}"})
        validated = subprocess.run([PERCH, "validate", STUDY, "--set", "controllers.Mod.position_gain_Npm=9.1",
                                    "--set", "monte_carlo.samples=500",
                                    "--set", "monte_carlo.perturbations.u0_mps=!Uniform {min: -0.2, max: 0.2}"],
                                   capture_output=True, text=True, check=True).stdout
        self.assertTrue(validated.split("\n", 1)[1].startswith(study.resolved_yaml), "validate prints the resolved study")
        self.assertEqual(study.samples, 500)

    def test_a_refused_override_names_it_as_the_cli_does(self):
        with self.assertRaises(perch.StudyError) as raised:
            perch.load_study(STUDY, set={"controllers.Mod.position_gain": 9.1})
        self.assertIn("--set controllers.Mod.position_gain=9.1: unknown key controllers[1].position_gain (known keys",
                      str(raised.exception))
        with self.assertRaises(perch.StudyError) as raised:
            perch.load_study(STUDY, set={"controllers.Nope.position_gain_Npm": 1})
        self.assertIn("no entry named Nope (its entries: GTC, Mod", str(raised.exception))
        with self.assertRaises(TypeError):
            perch.load_study(STUDY, set=[("monte_carlo.samples", 3)])

    def test_from_dict_of_to_dict_is_the_same_study(self):
        study = perch.load_study(STATEFUL)
        tree = study.to_dict()
        self.assertIsInstance(tree["vehicle"]["mass_kg"], float)
        self.assertEqual(perch.Study.from_dict(tree).resolved_yaml, study.resolved_yaml)
        tree["monte_carlo"]["samples"] = 64
        changed = perch.Study.from_dict(tree, set={"monte_carlo.seed": 9})
        self.assertEqual((changed.samples, changed.seed), (64, 9))
        with self.assertRaises(perch.StudyError) as raised:
            perch.Study.from_dict({"name": "x", "vehicle": {"mass_kg": -1}})
        self.assertIn("<dict>", str(raised.exception))
        self.assertIn("vehicle.mass_kg = -1", str(raised.exception))


class Running(unittest.TestCase):
    def test_the_gil_is_released_and_progress_sees_every_block(self):
        study = perch.load_study(STUDY, samples=400, seed=3)
        ticks, stop = [0], threading.Event()

        def spin():
            while not stop.is_set():
                ticks[0] += 1
                time.sleep(0.001)

        calls = []
        thread = threading.Thread(target=spin)
        thread.start()
        time.sleep(0.05)
        before = ticks[0]
        start = time.monotonic()
        perch.run_mc(study, threads=1, progress=lambda done, total: calls.append((done, total)), block_size=100)
        elapsed = time.monotonic() - start
        during = ticks[0] - before
        stop.set()
        thread.join()
        self.assertEqual(calls, [(100, 400), (200, 400), (300, 400), (400, 400)])
        # A thread sleeping 1 ms per tick gets hundreds of ticks per second unless the GIL is held.
        self.assertGreater(during, max(10, 50 * elapsed), f"{during} ticks in {elapsed:.2f} s: the GIL was held")

    def test_a_bar_on_a_terminal_and_nothing_otherwise(self):
        import pty
        child = ("import sys; sys.path.insert(0, sys.argv[1]); import perch; "
                 "perch.run_mc(perch.load_study(sys.argv[2], samples=300, seed=2), block_size=100)")
        main, secondary = pty.openpty()
        process = subprocess.Popen([sys.executable, "-c", child, PYTHON_DIR, STUDY], stderr=secondary,
                                   stdout=subprocess.DEVNULL)
        os.close(secondary)
        seen = b""
        while True:
            try:
                chunk = os.read(main, 4096)
            except OSError:  # EIO: the child closed the terminal
                break
            if not chunk:
                break
            seen += chunk
        os.close(main)
        self.assertEqual(process.wait(timeout=120), 0)
        self.assertIn(b"perch mc paper_mc [", seen)
        self.assertIn(b"300/300", seen)
        piped = subprocess.run([sys.executable, "-c", child, PYTHON_DIR, STUDY], capture_output=True, text=True)
        self.assertEqual(piped.returncode, 0, piped.stderr)
        self.assertEqual(piped.stderr, "", "silent when stderr is not a terminal")

    def test_an_exception_in_the_progress_callable_stops_the_run(self):
        def boom(done, total):
            raise ZeroDivisionError("from progress")
        with self.assertRaises(ZeroDivisionError):
            perch.run_mc(perch.load_study(STUDY, samples=200, seed=1), progress=boom, block_size=50)

    def test_a_keyboard_interrupt_inside_the_progress_callable_is_interrupted_too(self):
        def interrupt(done, total):
            if done >= 100:
                raise KeyboardInterrupt
        with self.assertRaises(perch.Interrupted) as raised:
            perch.run_mc(perch.load_study(STUDY, samples=400, seed=1), threads=1, progress=interrupt, block_size=50)
        partial = raised.exception.partial
        self.assertGreaterEqual(partial.samples_done, 100)
        self.assertLess(partial.samples_done, 400)
        self.assertFalse(partial.summary["complete"])
        self.assertEqual(partial.rows, 4 * partial.samples_done)

    def test_sigint_raises_interrupted_with_the_partial_samples(self):
        child = r'''
import os, sys, json
sys.path.insert(0, sys.argv[1])
import perch
study = perch.load_study(sys.argv[2], samples=200000, seed=5)
def started(done, total):
    print("started", flush=True)
try:
    perch.run_mc(study, threads=2, progress=started, block_size=64)
    print(json.dumps({"interrupted": False}))
except perch.Interrupted as e:
    p = e.partial
    print(json.dumps({"interrupted": True, "keyboard": isinstance(e, KeyboardInterrupt), "done": p.samples_done,
                      "rows": p.rows, "complete": p.summary["complete"], "samples": p["sample"].tolist()[-1:]}))
'''
        process = subprocess.Popen([sys.executable, "-c", child, PYTHON_DIR, STUDY], stdout=subprocess.PIPE, text=True)
        self.assertEqual(process.stdout.readline().strip(), "started")
        time.sleep(0.3)
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=120)
        import json
        report = json.loads(output.strip().splitlines()[-1])
        self.assertTrue(report["interrupted"], report)
        self.assertTrue(report["keyboard"])
        self.assertFalse(report["complete"])
        self.assertGreater(report["done"], 0)
        self.assertLess(report["done"], 200000)
        self.assertEqual(report["done"] % 64, 0, "whole blocks only")
        self.assertEqual(report["rows"], report["done"] * 4)
        self.assertEqual(report["samples"], [report["done"] - 1])


def code_blocks(path, language):
    """The fenced blocks of a Markdown file as (language, text), in order."""
    import re
    with open(path, encoding="utf-8") as f:
        return [(m.group(1), m.group(2)) for m in re.finditer(r"```(\w*)\n(.*?)```", f.read(), re.S)
                if language is None or m.group(1) == language]


def run_snippet(code):
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    return subprocess.run([sys.executable, "-c", code], cwd=SOURCE, env=env, capture_output=True, text=True,
                          timeout=300)


class Docs(unittest.TestCase):
    def test_the_analysis_of_docs_python_md_prints_the_table_shown_there(self):
        blocks = code_blocks(os.path.join(SOURCE, "docs", "python.md"), None)
        index = next(i for i, (lang, text) in enumerate(blocks) if lang == "python" and "wilson" in text)
        run = run_snippet(blocks[index][1])
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertEqual(run.stdout.rstrip("\n"), blocks[index + 1][1].rstrip("\n"),
                         "docs/python.md's table is not what its code prints")

    def test_the_readme_example_runs(self):
        code = code_blocks(os.path.join(SOURCE, "README.md"), "python")[0][1]
        self.assertLessEqual(len(code.strip().splitlines()), 5, "README's example is five lines")
        run = run_snippet(code)
        self.assertEqual(run.returncode, 0, run.stderr)
        rates = eval(run.stdout.strip())  # a printed list of success rates
        self.assertEqual(len(rates), 4)
        self.assertTrue(all(0.0 <= r <= 1.0 for r in rates), rates)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
