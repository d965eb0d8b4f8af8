#!/usr/bin/python3
"""The same law three ways, in one process (docs/python.md, "Python laws"): the example plugin's
example_pid (C++, controllers/examples/pid/), its copy in plain Python (perch.Controller) and its
copy compiled with numba (perch.CompiledController). Each runs the study's samples alone after the
plugin's own PD, whose time is measured on its own and subtracted; the best of --repeat runs.
Prints runs per second per law and thread count, each against the plugin's, and the Python law's
calls per run and cost per call.

Usage: python_laws_benchmark.py BUILD_PYTHON_DIR PLUGIN [--samples N] [--repeat R]
  e.g. /usr/bin/python3 tests/benchmarks/python_laws_benchmark.py build/python \\
           build/tests/python/python_test_example_pid.so
"""
import argparse
import os
import sys
import tempfile
import time

parser = argparse.ArgumentParser()
parser.add_argument("python_dir")
parser.add_argument("plugin")
parser.add_argument("--samples", type=int, default=2000)
parser.add_argument("--repeat", type=int, default=3)
args = parser.parse_args()
sys.path.insert(0, os.path.realpath(args.python_dir))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
sys.argv = [sys.argv[0], args.python_dir, args.plugin]
import perch  # noqa: E402
import python_law_test as laws  # noqa: E402  (the laws the test checks against the plugin)

STUDY = """name: python_laws_benchmark
plugins: [{plugin}]
controllers:
  - {{name: PD, type: example_pd}}
{extra}monte_carlo:
  samples: {samples}
  seed: 3
  perturbations:
    pitch0_rad: !Uniform {{min: -0.1, max: 0.1}}
    u0_mps: !Uniform {{min: -0.2, max: 0.2}}
"""


def best_seconds(study, threads, controllers=None):
    best = float("inf")
    for _ in range(args.repeat):
        start = time.perf_counter()
        perch.run_mc(study, threads=threads, progress=False, controllers=controllers)
        best = min(best, time.perf_counter() - start)
    return best


def main():
    folder = tempfile.mkdtemp(prefix="perch_laws_bench_")
    plugin = os.path.realpath(args.plugin)

    def study(extra):
        path = os.path.join(folder, f"study{len(extra)}.yaml")
        with open(path, "w") as f:
            f.write(STUDY.format(plugin=plugin, extra=extra, samples=args.samples))
        return perch.load_study(path)
    base = study("")
    with_plugin = study("  - {name: PID, type: example_pid}\n")
    compiled = laws.compiled_laws()
    print(f"{args.samples} samples, best of {args.repeat}; runs/s of the PID law alone (the PD's time subtracted)")
    print("| law | threads | runs/s | vs the C++ plugin |")
    print("|---|---:|---:|---:|")
    for threads in (1, 2):
        alone = best_seconds(base, threads)
        rates = {}
        for name, seconds in (("C++ plugin (example_pid)", best_seconds(with_plugin, threads)),
                              ("numba (CompiledController)", best_seconds(base, threads, {"NbPID": compiled["NbPID"]})),
                              ("Python (Controller)", best_seconds(base, threads, {"PyPID": laws.PythonPid()}))):
            rates[name] = args.samples / max(seconds - alone, 1e-9)
        plugin_rate = rates["C++ plugin (example_pid)"]
        for name, rate in rates.items():
            print(f"| {name} | {threads} | {rate:.0f} | {rate / plugin_rate:.3f} |")
    # The Python law's cost per call: its calls per run counted, on one thread.
    counting = CountingPid()
    perch.run_mc(base, threads=1, progress=False, controllers={"PyPID": counting})
    calls = counting.calls / args.samples
    python_rate = args.samples / max(best_seconds(base, 1, {"PyPID": laws.PythonPid()}) - best_seconds(base, 1), 1e-9)
    print(f"Python law: {calls:.0f} calls per run, {1e6 / python_rate / calls:.2f} us per call (1 thread)")


class CountingPid(laws.PythonPid):
    calls = 0

    def compute(self, t, state, plan, memory):
        self.calls += 1
        return super().compute(t, state, plan, memory)


if __name__ == "__main__":
    main()
