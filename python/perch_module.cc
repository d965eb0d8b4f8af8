// The binding code of perch's Python module (the extension perch._perch; python/perch/__init__.py is
// the public face). It calls the libraries exactly as cli/ does: the study reader and ApplyOverrides,
// RunMonteCarloStudy (the pipeline under perch mc's RunMonteCarloIntoFolder, with memory as its
// store), RunCases, RunOne and ReplaySource. Results leave as columns typed by the writers' own Table Schemas
// (RecordsSchema, CasesSchema, TraceSchema), filled from the text the CSV writers produce, so a
// column here is the CLI's column bit for bit (shortest round-trip numbers parse back exactly).
// The GIL is released while anything runs; progress and Ctrl-C reach Python between blocks.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/contact_quantities.h"
#include "engine/monte_carlo.h"
#include "engine/run.h"
#include "engine/study/study_json.h"
#include "python/python_law.h"
#include "engine/study/study_reader.h"
#include "engine/study_overrides.h"
#include "reports/forms/controller_state_fields.h"
#include "reports/files/records_csv.h"
#include "reports/files/run_folder.h"
#include "reports/files/run_info.h"
#include "reports/files/trace_csv.h"
#include "reports/forms/case_report.h"
#include "reports/forms/summary_report.h"
#include "sweeps/replay_source.h"

namespace py = pybind11;

namespace perch {
namespace {

// perch's errors as Python exceptions: bad input (a study, a path, a sample index) is StudyError, a
// run-time failure RunError. Both are created in perch/__init__.py and registered here.
PyObject* g_study_error = nullptr;
PyObject* g_run_error = nullptr;

[[noreturn]] void Raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

void RaiseStatus(const Status& status) {
  Raise(status.code == StatusCode::kBadInput ? g_study_error : g_run_error, status.message);
}

// ---- Columns from CSV text, typed by a Table Schema ----

// One column being filled: numbers (an empty cell is NaN, as pandas reads it), integers or text.
struct Column {
  std::string name;
  char kind = 'n';  // 'n' number, 'i' integer, 's' string
  std::vector<double> numbers;
  std::vector<std::int64_t> integers;
  std::vector<std::string> strings;
};

class ColumnTable {
 public:
  explicit ColumnTable(const TableSchema& schema) {
    for (const TableField& f : schema.fields) {
      Column c;
      c.name = f.name;
      c.kind = f.type == "number" ? 'n' : f.type == "integer" ? 'i' : 's';
      columns_.push_back(std::move(c));
    }
  }

  // Rows of a CSV file without its header, each ending in a newline. Commas never appear inside a
  // cell (the writers replace them in messages), so a row splits on every comma.
  bool AppendRows(std::string_view text, std::string* error) {
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      const std::string_view line = text.substr(pos, end - pos);
      pos = end + 1;
      std::size_t start = 0;
      for (std::size_t i = 0; i < columns_.size(); ++i) {
        const std::size_t comma = i + 1 == columns_.size() ? line.size() : line.find(',', start);
        if (comma == std::string_view::npos) return Fail(error, line, "too few cells");
        if (!Append(&columns_[i], line.substr(start, comma - start))) {
          return Fail(error, line, "column " + columns_[i].name + " does not parse");
        }
        start = comma + 1;
      }
      ++rows_;
    }
    return true;
  }

  std::size_t rows() const { return rows_; }

  // Each column as a numpy array that owns its vector (no copy of the numbers); text as an object
  // array of str.
  py::dict ToDict() {
    py::dict out;
    for (Column& c : columns_) {
      if (c.kind == 'n') {
        out[py::str(c.name)] = Owning(std::move(c.numbers));
      } else if (c.kind == 'i') {
        out[py::str(c.name)] = Owning(std::move(c.integers));
      } else {
        py::array strings(py::dtype("O"), py::array::ShapeContainer{static_cast<py::ssize_t>(c.strings.size())});
        auto* cells = static_cast<PyObject**>(strings.mutable_data());
        for (std::size_t i = 0; i < c.strings.size(); ++i) {
          Py_XDECREF(cells[i]);
          cells[i] = py::str(c.strings[i]).release().ptr();
        }
        out[py::str(c.name)] = strings;
      }
    }
    return out;
  }

 private:
  template <typename T>
  static py::array Owning(std::vector<T>&& values) {
    auto* held = new std::vector<T>(std::move(values));
    py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>({static_cast<py::ssize_t>(held->size())}, held->data(), owner);
  }

  static bool Append(Column* c, std::string_view cell) {
    if (c->kind == 's') {
      c->strings.emplace_back(cell);
      return true;
    }
    if (c->kind == 'n') {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cell.empty()) {
        const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (r.ec != std::errc() || r.ptr != cell.data() + cell.size()) return false;
      }
      c->numbers.push_back(v);
      return true;
    }
    std::int64_t v = 0;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (cell.empty() || r.ec != std::errc() || r.ptr != cell.data() + cell.size()) return false;
    c->integers.push_back(v);
    return true;
  }

  static bool Fail(std::string* error, std::string_view line, const std::string& what) {
    *error = "internal error: a row the writer produced does not match its schema (" + what + "): " + std::string(line);
    return false;
  }

  std::vector<Column> columns_;
  std::size_t rows_ = 0;
};

// The rows of a whole CSV file (its header line, checked against the schema, dropped).
py::dict CsvColumns(const TableSchema& schema, const std::string& csv) {
  const std::size_t header_end = csv.find('\n');
  if (header_end == std::string::npos || csv.substr(0, header_end) != CsvHeader(schema)) {
    Raise(g_run_error, "internal error: the CSV header is not its schema's");
  }
  ColumnTable table(schema);
  std::string error;
  if (!table.AppendRows(std::string_view(csv).substr(header_end + 1), &error)) Raise(g_run_error, error);
  return table.ToDict();
}

// ---- The study ----

// A loaded study (perch.Study); run_mc applies its samples= and seed= to a copy, in memory.
struct PyStudy {
  Study study;
};

// samples= and seed= as the study's overrides; the CLI's --samples range (1 ... 2^40): the reader
// checks the study key, this the override.
StudyOverrides MakeOverrides(std::optional<std::int64_t> samples, std::optional<std::uint64_t> seed) {
  if (samples && (*samples < 1 || *samples > (std::int64_t{1} << 40))) {
    Raise(g_study_error, "samples = " + std::to_string(*samples) + ". Violated constraint: 1 <= samples <= 2^40");
  }
  StudyOverrides o;
  if (samples) o.samples = *samples;
  o.seed = seed;
  return o;
}

void RequireSamplesApply(const Study& study, const StudyOverrides& overrides) {
  if (overrides.samples >= 0 && !study.has_monte_carlo_perturbations()) {
    Raise(g_study_error, "samples: the study has no monte_carlo.perturbations; its " +
                             std::to_string(study.cases.size()) + " cases are the samples");
  }
}

// The study a call runs: the loaded one, with `laws` (Python controllers) appended; their errors,
// and a Ctrl-C inside one, come back through Check once the call has run.
struct WithLaws {
  std::optional<Study> extended;  // only with laws: the loaded study is not copied otherwise
  const Study* study = nullptr;
  MadeLaws laws;

  WithLaws(const Study& loaded, const py::list& python_laws) : study(&loaded) {
    if (python_laws.empty()) return;
    try {
      extended = StudyWithPythonLaws(loaded, python_laws, &laws);
    } catch (const std::invalid_argument& e) {
      Raise(g_study_error, e.what());
    }
    study = &*extended;
  }
  // perch.RunError for a law that failed (nothing of the call is returned); KeyboardInterrupt for
  // a Ctrl-C inside a law when the call cannot stop part-way (`stoppable`: run_mc reports it).
  void Check(bool stoppable) const {
    if (const std::string error = FirstLawError(laws); !error.empty()) Raise(g_run_error, error);
    if (!stoppable && AnyLawInterrupted(laws)) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
  }
};

// `text` non-empty: the study is that text (Study.from_dict's JSON) named `path` in messages.
std::shared_ptr<PyStudy> LoadStudy(const std::string& path, std::optional<std::int64_t> samples,
                                   std::optional<std::uint64_t> seed, std::vector<std::string> set,
                                   const std::string& text) {
  StudyOverrides overrides = MakeOverrides(samples, seed);
  overrides.set = std::move(set);
  auto loaded = std::make_shared<PyStudy>();
  Status status;
  {
    py::gil_scoped_release release;
    status = text.empty() ? LoadStudyFromFile(path, &loaded->study, overrides)
                          : LoadStudyFromText(text, path, &loaded->study, overrides);
  }
  if (!status.ok()) Raise(g_study_error, "invalid study: " + status.message);
  RequireSamplesApply(loaded->study, overrides);
  return loaded;
}

// ---- Monte Carlo ----

// The store of a run in memory: the record rows as FormatRecordRows writes them (records.csv),
// parsed into columns block by block, and each variant's contact values for the exact envelopes.
class MemoryStore : public McStore {
 public:
  explicit MemoryStore(const Study& study) : study_(study) {}

  void Prepare(const std::vector<PerturbationTarget>& columns) override {
    layout_ = MakeRecordsLayout(study_, columns);
    table_ = std::make_unique<ColumnTable>(RecordsSchema(layout_));
    streams_.assign(study_.controllers.size() * kContactQuantityCount, {});
  }
  Status Open(const McRange& range, McSummary*, std::uint64_t* start) override {
    *start = range.first;
    return Status::Ok();
  }
  Status Close(McSummary* summary) override {
    if (Status s = summary->SetContactEnvelopes(Scan()); !s.ok()) return Status::Failure("the contact envelope: " + s.message);
    return Status::Ok();
  }

  void Encode(std::uint64_t first, std::span<const Perturbation> perturbations, std::span<const RunResult> results,
              std::string* bytes) override {
    FormatRecordRows(layout_, first, perturbations, results, bytes);
  }
  Status Decode(std::uint64_t, const std::string&, std::vector<RunResult>*, std::uint64_t*) override {
    return Status::Internal("the Python module runs in one process (no MPI ranks)");
  }
  Status Store(std::uint64_t, std::uint64_t, const std::string& bytes, std::span<const RunResult> results) override {
    const std::size_t variants = layout_.controller_names.size();
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!results[i].verdict.contact) continue;
      const ContactValues values = ContactQuantities(results[i].outcome);
      for (std::size_t q = 0; q < kContactQuantityCount; ++q) streams_[ContactStream(i % variants, q)].push_back(values[q]);
    }
    // Python raises the message as it is, so it keeps its "internal error: " (the CLI's ReportStatus adds it).
    std::string error;
    if (!table_->AppendRows(bytes, &error)) return Status::Internal(error);
    return Status::Ok();
  }

  // The scan McSummary::SetContactEnvelopes reads: every stream once, from memory.
  RepeatableScan Scan() const {
    return [this](const StreamChunkVisitor& visit) {
      for (std::size_t s = 0; s < streams_.size(); ++s) visit(s, streams_[s]);
      return Status::Ok();
    };
  }
  ColumnTable& table() { return *table_; }

 private:
  const Study& study_;
  RecordsLayout layout_;
  std::unique_ptr<ColumnTable> table_;  // once Open knows the columns
  std::vector<std::vector<double>> streams_;
};

py::object JsonToPython(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

// Between blocks, on the run's thread: the GIL back for Python's signal check (Ctrl-C lowers no
// flag of ours: Python's handler only marks the signal) and the progress callable. A Ctrl-C met in
// the last block still raises perch.Interrupted (with every sample in .partial).
class PythonProgress : public ProgressReporter {
 public:
  PythonProgress(const py::object& callable, std::atomic<bool>* stop) : callable_(callable), stop_(stop) {}
  void Start(const std::string&, std::uint64_t total) override { total_ = total; }
  void Finish(std::uint64_t) override {}
  void Update(std::uint64_t next) override {
    if (python_error_) return;  // its exception is pending until the run ends
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
        python_error_ = *stop_ = true;  // a handler of the user's raised something else: re-raised after the run
        return;
      }
      PyErr_Clear();  // raised again by perch/__init__.py as perch.Interrupted, with the partial result
      signalled_ = *stop_ = true;
      return;
    }
    if (callable_.is_none()) return;
    try {
      callable_(next, total_);  // a run_mc has no shard: its samples start at 0
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) {
        signalled_ = *stop_ = true;  // Ctrl-C inside the progress callable
      } else {
        e.restore();  // re-raised after the run
        python_error_ = *stop_ = true;
      }
    }
  }
  bool python_error() const { return python_error_; }
  bool signalled() const { return signalled_; }

 private:
  const py::object& callable_;
  std::atomic<bool>* stop_;
  std::uint64_t total_ = 0;
  bool python_error_ = false;
  bool signalled_ = false;
};

// perch mc without its folder: (records dict, summary dict, samples done, interrupted, run info).
py::tuple RunMc(const PyStudy& given, std::optional<std::int64_t> samples, std::optional<std::uint64_t> seed,
                int threads, const py::object& progress, std::uint64_t block_size, const py::list& laws) {
  const WithLaws with(given.study, laws);
  Study study = *with.study;  // the overrides apply to a copy
  const StudyOverrides overrides = MakeOverrides(samples, seed);
  RequireSamplesApply(study, overrides);
  if (Status s = ApplyOverrides(overrides, &study); !s.ok()) RaiseStatus(s);
  std::atomic<bool> stop{false};
  PythonProgress reporter(progress, &stop);
  for (const PythonLaw* law : with.laws.python) law->StopOn(&stop);
  McOptions options;
  options.control = {.threads = threads, .block_size = block_size, .stop = &stop, .progress = &reporter};
  MemoryStore store(study);
  McSummary summary(study);
  McStudyRun run;
  Status status;
  {
    py::gil_scoped_release release;
    status = RunMonteCarloStudy(study, options, &store, &summary, &run);
  }
  if (reporter.python_error()) throw py::error_already_set();
  with.Check(true);
  if (!status.ok()) RaiseStatus(status);
  const McRange& range = run.range;
  RunInfo info;
  info.command = "perch.run_mc";
  info.wall_seconds = run.report.wall_seconds;
  info.threads = run.report.threads;
  info.samples = run.report.done - range.first;
  info.samples_run_now = info.samples;
  info.variants = study.controllers.size();
  info.interrupted = run.report.interrupted;
  info.max_rss_bytes = MaxResidentBytes();
  const SummaryProvenance provenance = McProvenance(study, range, !run.report.interrupted, PERCH_VERSION);
  return py::make_tuple(store.table().ToDict(), JsonToPython(SummaryJson(summary, provenance)), info.samples,
                        run.report.interrupted || reporter.signalled() || AnyLawInterrupted(with.laws),
                        JsonToPython(info.ToJson()));
}

// ---- Cases, one simulation, a replay ----

py::dict RunCasesColumns(const PyStudy& given, const py::list& laws) {
  const WithLaws with(given.study, laws);
  const Study& study = *with.study;
  if (study.cases.empty()) {
    Raise(g_study_error, "invalid study: " + study.source + ": the study has no cases. Expected a `cases:` list");
  }
  std::vector<CaseResult> results;
  {
    py::gil_scoped_release release;
    results = RunCases(study);
  }
  with.Check(false);
  return CsvColumns(CasesSchema(), CaseCsv(study, results));
}

// A run's outcome as a dict: the record's fields (RunResultFields) and the verdict as perch words it.
py::dict OutcomeDict(const RunResult& result) {
  RecordsLayout layout;
  layout.controller_names = {"-"};
  std::string rows;
  const Perturbation none{};
  FormatRecordRows(layout, 0, {&none, 1}, {&result, 1}, &rows);
  py::dict record = CsvColumns(RecordsSchema(layout), RecordsCsvPreamble(layout) + rows);
  py::dict out;
  for (const TableField& f : RunResultFields()) out[py::str(f.name)] = record[py::str(f.name)].attr("item")(0);
  out["verdict"] = VerdictText(result);
  return out;
}

// One run with its time series (TraceSchema's columns) and its outcome.
struct TracedRun {
  py::dict trace;
  py::dict outcome;
  RunResult result;
};

TracedRun RunTraced(const Study& study, std::size_t controller, const Perturbation& perturbation,
                    std::uint64_t run_index) {
  const std::vector<std::string> states = StateNames(study.controllers[controller].controller->States());
  std::vector<TraceRow> trace;
  TracedRun run;
  {
    py::gil_scoped_release release;
    Simulator simulator(study.simulation.solver);
    run.result = RunOne(study, controller, perturbation, run_index, &simulator, &trace);
  }
  run.trace = CsvColumns(TraceSchema(states), TraceCsv(trace, states));
  run.outcome = OutcomeDict(run.result);
  return run;
}

std::size_t ControllerIndex(const Study& study, const std::optional<std::string>& name) {
  std::size_t k = 0;
  if (name) {
    if (Status s = study.ControllerIndex("controller", *name, &k); !s.ok()) RaiseStatus(s);
  }
  return k;
}

// perch simulate: (trace, outcome, case name, controller name).
py::tuple Simulate(const PyStudy& given, const std::optional<std::string>& case_name,
                   const std::optional<std::string>& controller, const py::list& laws) {
  const WithLaws with(given.study, laws);
  const Study& study = *with.study;
  Case chosen{"nominal", {}};
  std::uint64_t case_index = 0;  // selects the sensor noise of a discrete flight computer
  if (case_name) {
    bool found = false;
    for (std::size_t i = 0; i < study.cases.size() && !found; ++i) {
      if (study.cases[i].name == *case_name) {
        chosen = study.cases[i];
        case_index = i;
        found = true;
      }
    }
    if (!found) Raise(g_study_error, "case " + *case_name + ": no such case in " + study.source);
  }
  const std::size_t k = ControllerIndex(study, controller);
  const TracedRun run = RunTraced(study, k, chosen.perturbation, case_index);
  with.Check(false);
  return py::make_tuple(run.trace, run.outcome, chosen.name, study.controllers[k].name);
}

// perch replay: per controller recorded (or the one named), (controller, trace, outcome, record),
// the record being that run's records.csv row as a dict of one-element arrays.
py::list Replay(const std::string& path, std::int64_t sample, const std::optional<std::string>& controller,
                const py::list& laws) {
  ReplaySource source;
  if (Status s = source.Open(path); !s.ok()) RaiseStatus(s);
  // An older perch's folder, not checked: a warning (an exception under -W error).
  if (!source.note().empty() && PyErr_WarnEx(PyExc_UserWarning, source.note().c_str(), 1) < 0) {
    throw py::error_already_set();
  }
  if (sample < 0) Raise(g_study_error, "sample = " + std::to_string(sample) + ". Violated constraint: sample >= 0");
  ReplaySample chosen;
  if (Status s = source.Sample(static_cast<std::uint64_t>(sample), &chosen); !s.ok()) RaiseStatus(s);
  // Python laws join a study file's controllers (a run folder replays what it ran).
  if (!laws.empty() && source.kind() != ReplayKind::kStudy) {
    Raise(g_study_error, "controllers=: " + path + " is a run folder, which replays the controllers it ran; give "
                         "the study file to replay a sample with Python laws");
  }
  const WithLaws with(source.study(), laws);
  const Study& study = *with.study;
  std::vector<std::size_t> controllers = source.controllers();
  for (std::size_t k = source.study().controllers.size(); k < study.controllers.size(); ++k) controllers.push_back(k);
  if (controller) {
    const std::size_t k = ControllerIndex(study, controller);
    bool recorded = false;
    for (std::size_t r : controllers) recorded = recorded || r == k;
    if (!recorded) {
      Raise(g_study_error, "controller " + *controller + ": the " + ToString(source.kind()) + " records hold only " +
                               study.controllers[controllers[0]].name);
    }
    controllers = {k};
  }
  py::list out;
  for (std::size_t k : controllers) {
    const TracedRun run = RunTraced(study, k, chosen.perturbation, chosen.run_index);
    const RecordsLayout study_layout = MakeRecordsLayout(study, source.columns());
    const RecordsLayout layout = SelectVariants(study_layout, {k});
    std::string rows = RecordsCsvPreamble(study_layout);
    FormatRecordRows(layout, static_cast<std::uint64_t>(sample), {&chosen.perturbation, 1}, {&run.result, 1}, &rows);
    out.append(py::make_tuple(study.controllers[k].name, run.trace, run.outcome,
                              CsvColumns(RecordsSchema(study_layout), rows)));
  }
  with.Check(false);
  return out;
}

// pybind11 imports numpy and looks up its dtypes inside function-local statics on first use. Two
// threads reaching that first use at once deadlock (one holds the static's guard while the import
// lets the GIL go, the other waits on the guard holding the GIL), and a Ctrl-C during the import
// escapes a run as a bare KeyboardInterrupt. So every numpy object this module builds (float64 and
// int64 arrays, object dtype) is made once here, while the module loads (issue 25 item 5).
void InitialiseNumpy() {
  py::module_::import("numpy");
  py::array_t<double> numbers(0);
  py::array_t<std::int64_t> integers(0);
  py::dtype text("O");
}

}  // namespace
}  // namespace perch

PYBIND11_MODULE(_perch, m) {
  using namespace perch;
  InitialiseNumpy();
  m.doc() = "perch's binding code; use the package perch (perch/__init__.py)";
  py::class_<PyStudy, std::shared_ptr<PyStudy>>(m, "Study", "A validated study (perch.load_study)")
      .def_property_readonly("name", [](const PyStudy& s) { return s.study.name; })
      .def_property_readonly("source", [](const PyStudy& s) { return s.study.source; })
      .def_property_readonly("controllers",
                             [](const PyStudy& s) {
                               std::vector<std::string> names;
                               for (const ControllerSpec& c : s.study.controllers) names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("cases",
                             [](const PyStudy& s) {
                               std::vector<std::string> names;
                               for (const Case& c : s.study.cases) names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("samples", [](const PyStudy& s) { return s.study.monte_carlo.samples; })
      .def_property_readonly("seed", [](const PyStudy& s) { return s.study.monte_carlo.seed; })
      .def_property_readonly("has_monte_carlo", [](const PyStudy& s) { return s.study.has_monte_carlo_perturbations(); })
      .def_property_readonly("resolved_yaml", [](const PyStudy& s) { return s.study.resolved_yaml; })
      .def("_resolved_json", [](const PyStudy& s) { return ResolvedStudyJson(s.study); })
      .def("__repr__", [](const PyStudy& s) {
        return "<perch.Study " + s.study.name + " from " + s.study.source + ": " +
               std::to_string(s.study.controllers.size()) + " controllers, " + std::to_string(s.study.cases.size()) +
               " cases" +
               (s.study.has_monte_carlo_perturbations()
                    ? ", " + std::to_string(s.study.monte_carlo.samples) + " Monte Carlo samples"
                    : std::string()) +
               ">";
      });
  m.def("_set_errors", [](py::object study_error, py::object run_error) {
    g_study_error = study_error.inc_ref().ptr();
    g_run_error = run_error.inc_ref().ptr();
  });
  m.def("load_study", &LoadStudy, py::arg("path"), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
        py::arg("set") = std::vector<std::string>{}, py::arg("text") = std::string());
  BindPlanView(m);
  m.def("run_mc", &RunMc, py::arg("study"), py::arg("samples"), py::arg("seed"), py::arg("threads"),
        py::arg("progress"), py::arg("block_size"), py::arg("laws"));
  m.def("run_cases", &RunCasesColumns, py::arg("study"), py::arg("laws"));
  m.def("simulate", &Simulate, py::arg("study"), py::arg("case"), py::arg("controller"), py::arg("laws"));
  m.def("replay", &Replay, py::arg("run_dir"), py::arg("sample"), py::arg("controller"), py::arg("laws"));
  m.attr("version") = PERCH_VERSION;
}
