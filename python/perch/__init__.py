"""perch from Python: load a study, run its Monte Carlo batch, its cases, one simulation or a replay.

The functions call perch's own libraries (no executable, no files written); the results are the
CLI's to the bit: the columns of records.csv, cases.csv and the trace CSVs, as dicts of numpy arrays.

    import perch
    study = perch.load_study("configs/paper_mc.yaml", samples=2000, seed=7)
    result = perch.run_mc(study, threads=2)
    print(result.summary["variants"][0]["success_rate"])
    df = result.to_pandas()          # one row per sample and controller, as records.csv

Errors: perch.StudyError (a ValueError) for bad input, with perch's message (file, key, value and
the violated constraint); perch.RunError (a RuntimeError) for a failure while running. Ctrl-C during
run_mc raises perch.Interrupted (a KeyboardInterrupt) whose .partial holds the finished samples.
"""
import json as _json
import sys as _sys
import time as _time

import numpy as _numpy

from . import _perch

__all__ = ["load_study", "run_mc", "run_cases", "simulate", "replay", "Study", "Controller", "CompiledController",
           "Records", "Trace", "StudyError", "RunError", "Interrupted", "STATE_NAMES", "REFERENCE_NAMES",
           "LAW_SIGNATURE", "__version__"]

__version__ = _perch.version
Study = _perch.Study


class StudyError(ValueError):
    """Bad input: a study that does not load, an unknown case or controller, a bad sample index."""


class RunError(RuntimeError):
    """A failure while running (I/O of a run folder, an internal check)."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during run_mc. .partial is the Records of the samples finished before it (their
    summary says "complete": false)."""

    def __init__(self, partial):
        super().__init__(f"interrupted after {partial.samples_done} samples (.partial holds them)")
        self.partial = partial


_perch._set_errors(StudyError, RunError)


class _Columns(dict):
    """A dict of numpy arrays, one per column, all of one length."""

    def to_pandas(self):
        """The columns as a pandas DataFrame (pandas must be installed), equal to what
        pandas.read_csv(FILE, float_precision="round_trip") reads from the CLI's CSV: an empty text
        cell is NaN there (a column of empty cells float64), so it is here too."""
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("to_pandas() needs pandas (Debian: python3-pandas; pip: pandas)") from e
        columns = {}
        for name, values in self.items():
            if values.dtype == object:
                empty = values == ""
                if empty.all():  # read_csv types a column of empty cells as float64 NaN
                    values = _numpy.full(len(values), _numpy.nan)
                elif empty.any():
                    values = _numpy.where(empty, _numpy.nan, values).astype(object)
            columns[name] = values
        return pandas.DataFrame(columns, copy=False)

    @property
    def rows(self):
        """The number of rows (len() is the number of columns, as for any dict)."""
        return len(next(iter(self.values()))) if self else 0

    def __repr__(self):
        return f"<perch.{type(self).__name__}: {self.rows} rows, columns {', '.join(self.keys())}>"


class Records(_Columns):
    """run_mc's and run_cases' results: the columns of records.csv (or cases.csv), one row per
    sample (case) and controller. run_mc's also have .summary (summary.json as a dict),
    .samples_done, .interrupted and .run_info."""

    summary = None
    samples_done = 0
    interrupted = False
    run_info = None


class Trace(_Columns):
    """One run's time series (the columns of perch simulate's CSV) with .outcome (how it ended, the
    contact state, each criterion's margin and the verdict), .controller and .case (simulate) or
    .sample and .record (replay: the run's records.csv row as a dict)."""

    outcome = None
    controller = None
    case = None
    sample = None
    record = None


class _Bar:
    """A tqdm-like bar on stderr when stderr is a terminal; nothing otherwise."""

    def __init__(self, label, stream=None):
        self.label = label
        self.stream = stream or _sys.stderr
        self.start = _time.monotonic()
        self.last = 0.0
        self.drawn = False

    def __call__(self, done, total):
        now = _time.monotonic()
        if done < total and now - self.last < 0.2:
            return
        self.last = now
        elapsed = now - self.start
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else 0.0
        width = 30
        filled = int(width * done / total) if total else width
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {100.0 * done / max(total, 1):3.0f}% "
                          f"{done}/{total}  {rate:.0f} samples/s  ETA {eta:.0f} s ")
        self.stream.flush()
        self.drawn = True

    def close(self):
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()


def _is_terminal(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _set_arguments(values):
    """set= as the CLI's --set KEY=VALUE arguments: a str value is YAML as written ("hover",
    "!Uniform {min: 0, max: 0.1}"), any other value its JSON form (9.1, True, [..], {..})."""
    if values is None:
        return []
    if not isinstance(values, dict):
        raise TypeError(f"set= takes a dict of study keys to values, not {type(values).__name__}")
    arguments = []
    for key, value in values.items():
        if not isinstance(key, str):
            raise TypeError(f"set=: the key {key!r} is not a str (a dotted path: 'controllers.Mod.position_gain_Npm')")
        arguments.append(f"{key}={value if isinstance(value, str) else _json.dumps(value)}")
    return arguments


def load_study(path, set=None, **overrides):  # noqa: A002 (set= is the CLI's --set)
    """Load and validate a study YAML file, as every perch command does.

    set= replaces values of the study, as the CLI's --set KEY=VALUE: a dict of dotted paths of the
    resolved study (a list's entry by its name) to values, e.g. {"controllers.Mod.position_gain_Npm":
    9.1, "monte_carlo.samples": 500}. Overrides, by keyword, as the CLI's options: samples=
    (monte_carlo.samples, 1 ... 2^40) and seed= (monte_carlo.seed, 0 ... 2^64 - 1). Both go through
    the reader's validation and appear in the study's resolved_yaml. Raises StudyError with perch's
    message when the study or an override is invalid."""
    unknown = [key for key in overrides if key not in ("samples", "seed")]
    if unknown:
        raise TypeError(f"load_study: unknown override(s) {', '.join(sorted(unknown))}; "
                        "expected set=, samples= or seed= (monte_carlo.samples, monte_carlo.seed)")
    return _perch.load_study(str(path), overrides.get("samples"), overrides.get("seed"), _set_arguments(set))



def _study_from_dict(document, set=None):  # noqa: A002
    """A study from a dict of the study file's form (what Study.to_dict returns; a distribution as
    {"distribution": "uniform", "min": ..., "max": ...}), validated as a file is. Relative paths in it
    (cases_file, plugins) are relative to the working directory. set= as load_study's."""
    if not isinstance(document, dict):
        raise TypeError(f"Study.from_dict takes a dict, not {type(document).__name__}")
    return _perch.load_study("<dict>", None, None, _set_arguments(set), _json.dumps(document))


def _study_to_dict(study):
    """The study's resolved form (every value it uses, defaults included) as a dict: the tree of
    study.resolved.yaml, which Study.from_dict reads back to the same study."""
    return _json.loads(study._resolved_json())


Study.from_dict = staticmethod(_study_from_dict)
Study.to_dict = _study_to_dict

# The plant state a law is handed, in this order (engine/core/model.h's StateIndex).
STATE_NAMES = ("x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps",
               "rotor1_radps", "rotor2_radps", "rotor3_radps", "rotor4_radps")


class Controller:
    """A controller law written in Python: subclass it, give it gains in __init__, and pass an
    instance to run_mc, run_cases, simulate or replay as controllers={"Name": law}.

    compute(t, state, plan) -> (thrust_N, moment_Nm): the command at time t (s) for the measured
    state (a read-only numpy array in STATE_NAMES order), with plan.at_time(t), plan.at_position(x)
    and plan.time_at_position(x) giving the nominal plan's ReferencePoint (x_m, z_m, u_mps, w_mps,
    ax_mps2, az_mps2, pitch_rad, pitch_rate_radps, pitch_accel_radps2, pitch_jerk_radps3, thrust_N).

    A law with memory (an integrator, a filter) names its states, each ending in its unit, in
    state_names, and defines either derivative(t, state, plan, memory) -> d(memory)/dt (continuous
    states, integrated with the plant) or update(t, state, plan, memory) -> next memory (at the
    flight computer's ticks; the study's flight_computer.rate_hz must be > 0); then compute takes
    the memory as a fourth argument, and initial_state(state, plan) gives it at t = 0 (default:
    zeros). perch keeps the memory, never the law: a law must not change itself in its calls (one
    instance serves every run and thread), so that every record depends only on its sample.
    docs/python.md has the contract, an example and the cost per call."""

    state_names = ()
    derivative = None
    update = None

    def compute(self, t, state, plan, memory=None):
        raise NotImplementedError("a perch.Controller defines compute(t, state, plan) -> (thrust_N, moment_Nm)")


# A compiled law's functions, each a @numba.cfunc(LAW_SIGNATURE):
#   f(t, state, reference_by_time, reference_by_position, memory, out)
# state: STATE_NAMES; each reference: REFERENCE_NAMES, the plan at time t and at the measured x;
# memory: the law's states (a pointer to one 0.0 without any); out: what the function gives.
LAW_SIGNATURE = ("void(float64, CPointer(float64), CPointer(float64), CPointer(float64), CPointer(float64), "
                 "CPointer(float64))")
REFERENCE_NAMES = ("time_s", "x_m", "z_m", "u_mps", "w_mps", "ax_mps2", "az_mps2", "pitch_rad", "pitch_rate_radps",
                   "pitch_accel_radps2", "pitch_jerk_radps3", "thrust_N")
_COMPILED_SIGNATURE = "(float64, float64*, float64*, float64*, float64*, float64*) -> none"


class CompiledController(Controller):
    """A law compiled with numba: perch calls its functions through their C pointers, without the
    interpreter and without the GIL, on every thread. Each function is a
    @numba.cfunc(perch.LAW_SIGNATURE) f(t, state, reference_by_time, reference_by_position, memory,
    out) that writes its result into out (numba.carray(out, n) gives the array): compute writes
    (thrust_N, moment_Nm); with state_names, derivative (continuous states) or update (at the
    flight computer's ticks) writes the memory's derivative or next value, and initial_state the
    memory at t = 0 (default zeros). A non-finite value written is a RunError naming the law.
    docs/python.md has an example and its speed against the same law as a plugin and in Python."""

    def __init__(self, compute, state_names=(), derivative=None, update=None, initial_state=None):
        functions = {"compute": compute, "derivative": derivative, "update": update, "initial_state": initial_state}
        for method, function in functions.items():
            if function is None:
                continue
            signature = str(getattr(function, "_sig", ""))
            if not hasattr(function, "address") or signature != _COMPILED_SIGNATURE:
                raise StudyError(f"CompiledController: {method} is not a @numba.cfunc(perch.LAW_SIGNATURE) "
                                 f"(its signature: {signature or 'none'})")
        self.state_names = tuple(state_names)
        if self.state_names and (derivative is None) == (update is None):
            raise StudyError("CompiledController: a law with state_names gives exactly one of derivative= and update=")
        if not self.state_names and (derivative is not None or update is not None or initial_state is not None):
            raise StudyError("CompiledController: derivative=, update= and initial_state= need state_names")
        self._functions = functions  # kept alive while perch holds their addresses
        self._addresses = [0 if functions[m] is None else functions[m].address
                           for m in ("compute", "derivative", "update", "initial_state")]

    def compute(self, t, state, plan, memory=None):
        raise RuntimeError("a CompiledController runs through its compiled functions, in perch")


def _laws(controllers):
    """controllers= as (name, law) pairs, in the dict's order, after the study's own."""
    if controllers is None:
        return []
    if not isinstance(controllers, dict):
        raise TypeError(f"controllers= takes a dict of names to perch.Controller, not {type(controllers).__name__}")
    laws = []
    for name, law in controllers.items():
        if not isinstance(name, str) or not name:
            raise StudyError(f"controllers=: the name {name!r} is not a non-empty str")
        if not isinstance(law, Controller):
            raise StudyError(f"controllers={{{name!r}: ...}}: {type(law).__name__} is not a perch.Controller "
                             "(subclass perch.Controller and define compute)")
        laws.append((name, law))
    return laws


def run_mc(study, samples=None, seed=None, threads=None, progress=None, block_size=256, controllers=None):
    """perch mc without its folder: every sample of the study's Monte Carlo design (or its cases)
    through every controller, the study's and then controllers= ({name: perch.Controller}, Python
    laws). samples= and seed= replace the study's (as perch mc --samples --seed); threads=
    (default: all cores) does not change any result. progress: None draws a bar when stderr is a
    terminal, False draws nothing, a callable is called as progress(done, total) after each block of
    block_size samples. Ctrl-C raises Interrupted after the current block. A Python law that raises
    or returns a non-finite number or the wrong shape raises RunError naming it (no records)."""
    if threads is None:
        threads = 0
    elif threads < 1:
        raise StudyError(f"threads = {threads}. Violated constraint: threads >= 1 (None: all cores)")
    if block_size < 1:
        raise StudyError(f"block_size = {block_size}. Violated constraint: block_size >= 1")
    bar = None
    if progress is None and _is_terminal(_sys.stderr):
        bar = progress = _Bar(f"perch mc {study.name}")
    elif progress is None or progress is False:
        progress = None
    try:
        columns, summary, done, interrupted, info = _perch.run_mc(study, samples, seed, threads, progress, block_size,
                                                                  _laws(controllers))
    finally:
        if bar is not None:
            bar.close()
    result = Records(columns)
    result.summary = summary
    result.samples_done = done
    result.interrupted = interrupted
    result.run_info = info
    if interrupted:
        raise Interrupted(result)
    return result


def run_cases(study, controllers=None):
    """perch cases without its folder: every explicit case through every controller (and the Python
    laws of controllers=), the columns of cases.csv (case-major). StudyError when the study has no cases."""
    return Records(_perch.run_cases(study, _laws(controllers)))


def _trace(columns, outcome, controller, **attributes):
    trace = Trace(columns)
    trace.outcome = outcome
    trace.controller = controller
    for key, value in attributes.items():
        setattr(trace, key, value)
    return trace


def simulate(study, case=None, controller=None, controllers=None):
    """perch simulate: one case (default: the nominal plan) with one controller (default: the
    study's first; controller= may name a Python law of controllers=), as a Trace (time series
    columns and .outcome)."""
    columns, outcome, case_name, controller_name = _perch.simulate(study, case, controller, _laws(controllers))
    return _trace(columns, outcome, controller_name, case=case_name)


def replay(run_dir, sample, controller=None, controllers=None):
    """perch replay: sample `sample` of a folder perch wrote (mc, shard, merge, cases, sweep, rare)
    or of a study file's own design, rerun exactly. With controller= a Trace; without, a dict
    {controller name: Trace} of every recorded controller. Each Trace's .record is its records.csv
    row (a dict of one-element arrays), equal to the folder's row."""
    runs = _perch.replay(str(run_dir), sample, controller, _laws(controllers))
    traces = {}
    for name, columns, outcome, record in runs:
        traces[name] = _trace(columns, outcome, name, sample=sample, record=Records(record))
    return traces[runs[0][0]] if controller is not None else traces
