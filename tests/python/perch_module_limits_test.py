#!/usr/bin/python3
"""The Python module under hostile use, each probe in a fresh interpreter (a crash or a hang is a
failed test, not a dead test runner):

- threads= beyond the library's bound (engine/run_control.h kMaxThreads, the CLI's --threads bound
  too) raises perch.StudyError naming the value and the bound, instead of crashing (issue 25 item 6);
- two threads calling run_mc or replay at once as the interpreter's first calls, before anything
  has imported numpy, both finish: numpy is imported when the module loads, not lazily inside a
  call where pybind11's one-time initialisation races with the import (issue 25 item 5).

Usage: perch_module_limits_test.py BUILD_PYTHON_DIR PERCH_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import unittest

PYTHON_DIR, PERCH, SOURCE = (os.path.realpath(p) for p in sys.argv[1:4])
STUDY = os.path.join(SOURCE, "configs", "paper_mc.yaml")


def child(code, *args, timeout=120):
    """Runs code in a fresh interpreter that has perch on its path; a hang fails after timeout."""
    prelude = "import sys\nsys.path.insert(0, sys.argv[1])\n"
    return subprocess.run([sys.executable, "-c", prelude + code, PYTHON_DIR, *args], capture_output=True,
                          text=True, timeout=timeout)


class ThreadsBound(unittest.TestCase):
    def test_too_many_threads_is_a_study_error_not_a_crash(self):
        run = child("import perch\n"
                    "study = perch.load_study(sys.argv[2], samples=4, seed=1)\n"
                    "try:\n"
                    "    perch.run_mc(study, threads=100000, progress=False)\n"
                    "    print('ran')\n"
                    "except perch.StudyError as e:\n"
                    "    print('StudyError:', e)\n", STUDY)
        self.assertEqual(run.returncode, 0, f"exit {run.returncode}: {run.stderr[-600:]}")
        self.assertIn("StudyError: threads = 100000", run.stdout)
        self.assertIn("threads <= 1024", run.stdout)

    def test_the_bound_itself_is_accepted_and_the_cli_has_the_same_bound(self):
        run = child("import perch\n"
                    "r = perch.run_mc(perch.load_study(sys.argv[2], samples=2, seed=1), threads=1024,"
                    " progress=False)\n"
                    "print(r.samples_done)\n", STUDY)
        self.assertEqual(run.returncode, 0, run.stderr[-600:])
        self.assertEqual(run.stdout.strip(), "2")
        cli = subprocess.run([PERCH, "mc", STUDY, "--samples", "2", "--threads", "1025", "--no-report",
                              "--out", os.path.join(tempfile.mkdtemp(), "run")], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 2, cli.stderr)
        self.assertIn("1024", cli.stderr)


class FirstCallsFromThreads(unittest.TestCase):
    TWO_THREADS = ("import threading\n"
                   "import perch\n"
                   "{setup}\n"
                   "errors = []\n"
                   "def work():\n"
                   "    try:\n"
                   "        {call}\n"
                   "    except BaseException as e:\n"
                   "        errors.append(repr(e))\n"
                   "threads = [threading.Thread(target=work) for _ in range(2)]\n"
                   "[t.start() for t in threads]\n"
                   "[t.join() for t in threads]\n"
                   "print('errors:', errors)\n")

    def assert_finishes(self, setup, call, *args):
        code = self.TWO_THREADS.format(setup=setup, call=call)
        for attempt in range(5):  # the race was lost most times; five fresh interpreters
            try:
                run = child(code, *args, timeout=60)
            except subprocess.TimeoutExpired:
                self.fail(f"attempt {attempt}: two threads' first calls deadlocked ({call})")
            self.assertEqual(run.returncode, 0, run.stderr[-600:])
            self.assertIn("errors: []", run.stdout)

    def test_two_threads_run_mc_at_once(self):
        self.assert_finishes("study = perch.load_study(sys.argv[2], samples=4, seed=1)",
                             "perch.run_mc(study, threads=1, progress=False)", STUDY)

    def test_two_threads_replay_at_once(self):
        out = os.path.join(tempfile.mkdtemp(), "run")
        made = subprocess.run([PERCH, "mc", STUDY, "--samples", "4", "--no-report", "--out", out],
                              capture_output=True, text=True)
        self.assertEqual(made.returncode, 0, made.stderr)
        self.assert_finishes("", "perch.replay(sys.argv[2], 1)", out)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
