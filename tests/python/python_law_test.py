#!/usr/bin/python3
"""Python laws (perch.Controller, python/python_law.cc, issue 29): a Python copy of the example
plugin's two laws (controllers/examples/pid/example_controllers.cc, built here as a plugin) gives
the plugin's records in every contact quantity to within 1e-9, on 1 and 2 threads alike; a law
that raises, returns NaN or the wrong shape is a RunError naming it, with no records; a clashing
name, a non-Controller and discrete states on the continuous flight computer are StudyErrors.

Usage: python_law_test.py BUILD_PYTHON_DIR PLUGIN
"""
import math
import os
import sys
import tempfile
import time
import unittest

PYTHON_DIR, PLUGIN = (os.path.realpath(p) for p in sys.argv[1:3])
sys.argv[1:] = sys.argv[3:]
sys.path.insert(0, PYTHON_DIR)

import numpy as np  # noqa: E402
import perch  # noqa: E402

INERTIA_KGM2 = 0.002
THETA, Q = perch.STATE_NAMES.index("pitch_rad"), perch.STATE_NAMES.index("q_radps")


class PythonPd(perch.Controller):
    def __init__(self, pitch_gain_Nmprad=0.8, pitch_rate_gain_Nmsprad=0.064):
        self.k_theta, self.k_omega = pitch_gain_Nmprad, pitch_rate_gain_Nmsprad

    def pd(self, t, state, plan):
        ref = plan.at_time(t)
        moment = (INERTIA_KGM2 * ref.pitch_accel_radps2 - self.k_theta * (state[THETA] - ref.pitch_rad)
                  - self.k_omega * (state[Q] - ref.pitch_rate_radps))
        return ref.thrust_N, moment

    def compute(self, t, state, plan):
        return self.pd(t, state, plan)


class PythonPid(PythonPd):
    state_names = ("pitch_error_integral_rads",)

    def __init__(self, integral_gain_Nmprads=2.0, **gains):
        super().__init__(**gains)
        self.k_i = integral_gain_Nmprads

    def compute(self, t, state, plan, memory):
        thrust, moment = self.pd(t, state, plan)
        return thrust, moment - self.k_i * memory[0]

    def derivative(self, t, state, plan, memory):
        return [state[THETA] - plan.at_time(t).pitch_rad]


STUDY = """name: python_laws
plugins: [{plugin}]
controllers:
  - name: PD
    type: example_pd
  - name: PID
    type: example_pid
monte_carlo:
  samples: 40
  seed: 3
  perturbations:
    pitch0_rad: !Uniform {{min: -0.1, max: 0.1}}
    u0_mps: !Uniform {{min: -0.2, max: 0.2}}
"""
# The contact state and every criterion's margin (records.csv's columns).
CONTACT = ["time_s", "x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps", "margin_min_normal_speed_mps",
           "margin_max_normal_speed_mps", "margin_tangential_speed_mps", "margin_pitch_rad", "margin_pitch_rate_radps",
           "margin_height_m", "margin_contact_time_s"]


def compiled_laws():
    """The same two laws compiled with numba (perch.CompiledController)."""
    import numba
    from numba import carray
    pitch, pitch_rate, pitch_accel, thrust = (perch.REFERENCE_NAMES.index(n) for n in (
        "pitch_rad", "pitch_rate_radps", "pitch_accel_radps2", "thrust_N"))

    @numba.cfunc(perch.LAW_SIGNATURE)
    def pd(t, state, by_time, by_position, memory, out):
        s, r, o = carray(state, 10), carray(by_time, 12), carray(out, 2)
        o[0] = r[thrust]
        o[1] = INERTIA_KGM2 * r[pitch_accel] - 0.8 * (s[THETA] - r[pitch]) - 0.064 * (s[Q] - r[pitch_rate])

    @numba.cfunc(perch.LAW_SIGNATURE)
    def pid(t, state, by_time, by_position, memory, out):
        s, r, m, o = carray(state, 10), carray(by_time, 12), carray(memory, 1), carray(out, 2)
        o[0] = r[thrust]
        o[1] = (INERTIA_KGM2 * r[pitch_accel] - 0.8 * (s[THETA] - r[pitch]) - 0.064 * (s[Q] - r[pitch_rate])
                - 2.0 * m[0])

    @numba.cfunc(perch.LAW_SIGNATURE)
    def integral(t, state, by_time, by_position, memory, out):
        s, r, o = carray(state, 10), carray(by_time, 12), carray(out, 1)
        o[0] = s[THETA] - r[pitch]

    return {"NbPD": perch.CompiledController(pd),
            "NbPID": perch.CompiledController(pid, state_names=("pitch_error_integral_rads",), derivative=integral)}


def have_numba():
    try:
        import numba  # noqa: F401
        return True
    except ImportError:
        return False


class Raising(perch.Controller):
    def __init__(self, result):
        self.result = result

    def compute(self, t, state, plan):
        if isinstance(self.result, Exception):
            raise self.result
        return self.result


class PythonLaws(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="perch_python_law_")
        path = os.path.join(cls.folder, "study.yaml")
        with open(path, "w") as f:
            f.write(STUDY.format(plugin=PLUGIN))
        cls.study = perch.load_study(path)

    def rows(self, result, name):
        chosen = result["controller"] == name
        return {column: result[column][chosen] for column in result if column != "controller"}

    def test_the_python_copies_give_the_plugins_records(self):
        laws = {"PyPD": PythonPd(), "PyPID": PythonPid()}
        for threads in (1, 2):
            result = perch.run_mc(self.study, threads=threads, progress=False, controllers=laws)
            for plugin_name, python_name in (("PD", "PyPD"), ("PID", "PyPID")):
                ours, theirs = self.rows(result, python_name), self.rows(result, plugin_name)
                self.assertTrue(np.array_equal(ours["success"], theirs["success"]), f"{python_name} success")
                for column in CONTACT:
                    worst = np.nanmax(np.abs(ours[column] - theirs[column]))
                    self.assertLessEqual(worst, 1e-9, f"{python_name} {column}, {threads} thread(s)")
            self.assertIn("controller_pitch_error_integral_rads", result)

    @unittest.skipUnless(have_numba(), "needs python3-numba (bash setup.sh test installs it)")
    def test_the_numba_copies_give_the_plugins_records_on_every_thread(self):
        for threads in (1, 2):
            result = perch.run_mc(self.study, threads=threads, progress=False, controllers=compiled_laws())
            for plugin_name, compiled_name in (("PD", "NbPD"), ("PID", "NbPID")):
                ours, theirs = self.rows(result, compiled_name), self.rows(result, plugin_name)
                self.assertTrue(np.array_equal(ours["success"], theirs["success"]), f"{compiled_name} success")
                for column in CONTACT:
                    worst = np.nanmax(np.abs(ours[column] - theirs[column]))
                    self.assertLessEqual(worst, 1e-9, f"{compiled_name} {column}, {threads} thread(s)")

    @unittest.skipUnless(have_numba(), "needs python3-numba (bash setup.sh test installs it)")
    def test_a_compiled_law_that_writes_nan_is_a_run_error(self):
        import numba

        @numba.cfunc(perch.LAW_SIGNATURE)
        def bad(t, state, by_time, by_position, memory, out):
            out[0] = 1.0
            out[1] = np.nan
        with self.assertRaises(perch.RunError) as raised:
            perch.run_mc(self.study, progress=False, controllers={"NbBad": perch.CompiledController(bad)})
        self.assertIn("controller NbBad (compiled): compute wrote a non-finite value at index 1", str(raised.exception))
        with self.assertRaises(perch.StudyError) as raised:
            perch.CompiledController(lambda t: t)
        self.assertIn("is not a @numba.cfunc(perch.LAW_SIGNATURE)", str(raised.exception))

    def test_two_threads_give_the_records_of_one(self):
        one = perch.run_mc(self.study, threads=1, progress=False, controllers={"PyPID": PythonPid()})
        two = perch.run_mc(self.study, threads=2, progress=False, controllers={"PyPID": PythonPid()})
        for column in one:
            a, b = one[column], two[column]
            same = np.array_equal(a, b, equal_nan=True) if a.dtype.kind == "f" else np.array_equal(a, b)
            self.assertTrue(same, column)

    def test_simulate_run_cases_and_replay_take_the_laws(self):
        trace = perch.simulate(self.study, controller="PyPID", controllers={"PyPID": PythonPid()})
        self.assertEqual(trace.controller, "PyPID")
        replayed = perch.replay(self.study.source, 5, controller="PyPID", controllers={"PyPID": PythonPid()})
        recorded = perch.run_mc(self.study, threads=1, progress=False, controllers={"PyPID": PythonPid()})
        row = self.rows(recorded, "PyPID")
        self.assertEqual(float(replayed.record["u_mps"][0]), float(row["u_mps"][5]))
        tree = self.study.to_dict()
        tree["cases"] = [{"name": "nominal"}, {"name": "fast", "u0_mps": 0.2}]
        cases = perch.run_cases(perch.Study.from_dict(tree), controllers={"PyPID": PythonPid()})
        python = cases["controller"] == "PyPID"
        self.assertEqual(list(cases["case"][python]), ["nominal", "fast"])
        for column in ("u_mps", "pitch_rad"):  # the plugin's law on the same cases
            self.assertTrue(np.array_equal(cases[column][python], cases[column][cases["controller"] == "PID"]), column)

    def test_a_failing_law_is_a_run_error_naming_it(self):
        cases = [(ZeroDivisionError("no gains"), "compute raised ZeroDivisionError: no gains"),
                 ((math.nan, 0.0), "compute returned a non-finite value at index 0"),
                 ((1.0, 2.0, 3.0), "compute returned 3 values. Expected 2"),
                 (None, "compute returned <class 'NoneType'>. Expected a sequence of 2 numbers")]
        for result, message in cases:
            with self.assertRaises(perch.RunError) as raised:
                perch.run_mc(self.study, threads=2, progress=False, controllers={"Bad": Raising(result)})
            self.assertIn("controller Bad (Python): " + message, str(raised.exception))

    def test_refusals_before_running(self):
        with self.assertRaises(perch.StudyError) as raised:
            perch.run_mc(self.study, progress=False, controllers={"PD": PythonPd()})
        self.assertIn("PD is already a controller of the study", str(raised.exception))
        with self.assertRaises(perch.StudyError):
            perch.run_mc(self.study, progress=False, controllers={"X": object()})

        class Ticking(PythonPd):
            state_names = ("count",)

            def update(self, t, state, plan, memory):
                return [memory[0] + 1]

            def compute(self, t, state, plan, memory):
                return self.pd(t, state, plan)
        with self.assertRaises(perch.StudyError) as raised:
            perch.run_mc(self.study, progress=False, controllers={"Tick": Ticking()})
        self.assertIn("the study's flight computer is continuous", str(raised.exception))


class Interrupting(unittest.TestCase):
    """Ctrl-C while a Python law runs: run_mc stops after the block (threads 1: the law's own call
    meets the KeyboardInterrupt, which is not its error) with whole blocks of correct records."""

    def test_sigint_inside_a_python_law_raises_interrupted(self):
        import json
        import signal
        import subprocess
        folder = tempfile.mkdtemp(prefix="perch_python_law_sigint_")
        path = os.path.join(folder, "study.yaml")
        with open(path, "w") as f:
            f.write(STUDY.format(plugin=PLUGIN).replace("samples: 40", "samples: 100000"))
        child = r'''
import json, os, sys
study_file = sys.argv[3]
sys.path.insert(0, sys.argv[1])
sys.path.insert(0, sys.argv[4])
import perch
import python_law_test as laws
study = perch.load_study(study_file)
def started(done, total):
    print("started", flush=True)
try:
    perch.run_mc(study, threads=1, progress=started, block_size=32, controllers={"PyPID": laws.PythonPid()})
    print(json.dumps({"interrupted": False}))
except perch.Interrupted as e:
    p = e.partial
    py = p["controller"] == "PyPID"
    print(json.dumps({"interrupted": True, "done": p.samples_done, "rows": p.rows,
                      "finite": bool((p["u_mps"][py] == p["u_mps"][py]).all())}))
'''
        here = os.path.dirname(os.path.abspath(__file__))
        process = subprocess.Popen([sys.executable, "-c", child, PYTHON_DIR, PLUGIN, path, here],
                                   stdout=subprocess.PIPE, text=True)
        self.assertEqual(process.stdout.readline().strip(), "started")
        time.sleep(0.3)
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=120)
        report = json.loads(output.strip().splitlines()[-1])
        self.assertTrue(report["interrupted"], report)
        self.assertGreater(report["done"], 0)
        self.assertLess(report["done"], 100000)
        self.assertEqual(report["done"] % 32, 0, "whole blocks only")
        self.assertEqual(report["rows"], report["done"] * 3)
        self.assertTrue(report["finite"], "no record of the interrupted law is a NaN's")


class DocsExample(unittest.TestCase):
    """docs/python.md's "Python laws" code runs as written (from the source tree's root)."""

    @unittest.skipUnless(have_numba(), "needs python3-numba (bash setup.sh test installs it)")
    def test_the_examples_of_docs_python_md_run(self):
        source = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
        with open(os.path.join(source, "docs", "python.md")) as f:
            page = f.read()
        section = page[page.index("## Python laws"):page.index("## One analysis")]
        blocks = [block.split("```", 1)[0] for block in section.split("```python\n")[1:]]
        self.assertEqual(len(blocks), 2)
        here = os.getcwd()
        os.chdir(source)
        try:
            names = {}
            for block in blocks:
                exec(compile(block, "docs/python.md", "exec"), names)
        finally:
            os.chdir(here)
        for name in ("PID", "PID-numba"):
            chosen = names["result"]["controller"] == name
            if chosen.any():
                self.assertEqual(int(chosen.sum()), 500, name)
        self.assertIn("PID-numba", set(names["result"]["controller"]))


if __name__ == "__main__":
    unittest.main(verbosity=2)
