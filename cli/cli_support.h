// What every subcommand shares: loading a study or saying why not, the default output folder,
// finding a controller by name, writing a file or saying why not, the plan's one-line summary and
// the exit code of a library's Status. Messages go to stderr as "perch: ...".
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/exit_codes.h"
#include "engine/core/format.h"
#include "engine/core/status.h"
#include "engine/run_control.h"
#include "engine/study/study_reader.h"
#include "reports/files/output_folder.h"
#include "reports/pages/report_assets.h"

namespace perch {

// Where results go without --out: perch-out/<study name>/<leaf>, the leaf the command's own (mc, cases,
// sweep, sensitivity, tune, ablate_<controller>, replay, simulate), so no command's default folder
// holds another's files (issue 26: cases after replay found perch-out/<study> not empty).
std::string DefaultOutputDir(const Study& study, const std::string& leaf);

// Loads `config` (empty: the embedded default study); on failure prints "PREFIX: invalid study: ..."
// to `err`.
bool LoadStudyOrComplain(const std::string& config, Study* study, const StudyOverrides& overrides = {},
                         const std::string& prefix = "perch", std::ostream& err = std::cerr);

// The index of controller `name` (empty: `fallback`), or -1 after printing why (Study::ControllerIndex).
int FindControllerOrComplain(const Study& study, const std::string& name, int fallback = 0);

// Every controller's index (empty `name`), or the one `name` names; empty after printing why not.
std::vector<std::size_t> ChosenControllersOrComplain(const Study& study, const std::string& name);

// The writers below print the error (ReportStatus) and return its exit code, kExitSuccess when
// written: the code comes from the Status's kind (a file perch may not replace is bad input, I/O a
// run-time failure), never from the caller.
// WriteFileAtomically.
int WriteOrComplain(const std::string& path, const std::string& content);

// OutputFolder::WriteFile of `name` (relative to the folder).
int WriteOrComplain(OutputFolder& folder, const std::string& name, const std::string& content);

// A CSV and its Table Schema sidecar (reports/forms/table_schema.h), the sidecar first.
int WriteTableOrComplain(const std::string& path, const std::string& csv, const TableSchema& schema);
int WriteTableOrComplain(OutputFolder& folder, const std::string& name, const std::string& csv,
                       const TableSchema& schema);

// CheckOutputFileOrComplain of a CSV file and of its sidecar (SchemaSidecarPath). The CSV is perch's
// when its first line is the header perch writes, or when its sidecar is perch's (a records file
// of a study with other columns).
int CheckTableFileOrComplain(const std::string& path, const std::string& option, const std::vector<std::string>& inputs,
                             bool force, const std::string& csv, const TableSchema& schema);

// Creates the parent folder of `file` when it has one; as the writers above.
int EnsureParentOrComplain(const std::string& file);

// The plan's one line of numbers, as printed before results.
std::string PlanSummary(const Study& study);

// The report's notices on stderr as "perch report: ...", unless quiet.
ReportOptions ReportOptionsFor(bool quiet);
// MakeReport into `folder` (index.html, figures/), printing why not: kExitSuccess or kExitRuntimeFailure.
int MakeReportOrComplain(OutputFolder& folder, bool quiet);

// The end every writing command shares once its results are written: an interrupted run says what
// it kept and exits 130 or 143; a whole one draws the report (unless not asked) and lists what it
// wrote (unless quiet).
struct ResultsEnd {
  bool interrupted = false;
  std::string partial;       // "partial maps": "INTERRUPTED: partial maps in DIR (FILE says ...)"
  std::string results_file;  // the file that says "complete": false (sweep.json)
  bool report = false;       // MakeReport after a whole run
  bool quiet = false;
  std::string written;       // "sweep.json,sweep_cells.csv": printed as "wrote DIR/{...}"
};
int FinishResults(OutputFolder& folder, const ResultsEnd& end);

// Numeric options, parsed as the study's YAML values are (engine/core/format.h): decimal only, the
// whole text (`--samples 010` is ten, `1e4` is "expected an integer", `nan` is refused), then
// range-checked, so that no option silently clamps, wraps or reads octal. Bad values are usage
// errors (exit 2) naming the option.
[[noreturn]] void ThrowOptionError(const std::string& name, const std::string& text, const std::string& why);

// `set` receives the value when the option is given.
template <typename Integer>
  requires std::is_integral_v<Integer>
CLI::Option* AddIntegerOption(CLI::App* app, const std::string& name, std::function<void(Integer)> set, Integer min,
                              Integer max, const std::string& help) {
  const auto parse = [name, set, min, max](const std::string& text) {
    // Both parsers share one range check: an unsigned option reads 0 ... 2^64 - 1, a signed one int64.
    using Wide = std::conditional_t<std::is_unsigned_v<Integer>, std::uint64_t, std::int64_t>;
    Wide parsed = 0;
    std::string why;
    bool ok = false;
    if constexpr (std::is_unsigned_v<Integer>) ok = ParseUnsigned(text, &parsed, &why);
    else ok = ParseInteger(text, &parsed, &why);
    if (!ok && !why.starts_with("Violated constraint: 0 <= value")) ThrowOptionError(name, text, why);
    if (!ok || parsed < static_cast<Wide>(min) || parsed > static_cast<Wide>(max)) {
      ThrowOptionError(name, text,
                       "Violated constraint: " + std::to_string(min) + " <= " + name + " <= " + std::to_string(max));
    }
    set(static_cast<Integer>(parsed));
  };
  return app->add_option_function<std::string>(name, parse, help)->type_name("INT");
}
template <typename Integer>
  requires std::is_integral_v<Integer>
CLI::Option* AddIntegerOption(CLI::App* app, const std::string& name, Integer* value, Integer min, Integer max,
                              const std::string& help) {
  return AddIntegerOption<Integer>(app, name, [value](Integer v) { *value = v; }, min, max, help);
}

// A finite number with min <= value <= max (nan and inf refused).
CLI::Option* AddNumberOption(CLI::App* app, const std::string& name, double* value, double min, double max,
                             const std::string& help);

// --threads N, 1 <= N <= kMaxThreads (engine/run_control.h; 0, the default, is every core).
CLI::Option* AddThreadsOption(CLI::App* app, int* threads);
// --samples N, 1 <= N <= max (perch mc and ablate: the study's monte_carlo.samples; perch rare: its
// importance samples).
CLI::Option* AddSamplesOption(CLI::App* app, std::int64_t* samples, std::int64_t max, const std::string& help);
// --seed S, 0 <= S <= 2^64 - 1: the study's monte_carlo.seed.
CLI::Option* AddSeedOption(CLI::App* app, std::optional<std::uint64_t>* seed);
// --samples (up to 2^40) and --seed as the overrides of the study (engine/study_overrides.h).
void AddOverrideOptions(CLI::App* app, StudyOverrides* overrides);
// --set KEY=VALUE, repeatable (engine/study/set_overrides.h): into overrides->set.
CLI::Option* AddSetOption(CLI::App* app, StudyOverrides* overrides);

// A run's control from its command line: --threads, the signal flag of StopOnSignals and the
// progress bar (the block size stays the runner's own).
void SetRunControl(RunControl* control, int threads, ProgressReporter* progress);
// While alive, SIGINT and SIGTERM raise flag() instead of ending the process (a second one ends it
// at once): mc, sweep and gate finish the current block, write what they have marked incomplete and
// exit ExitCode(). One at a time.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();  // the default handlers back
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  static std::atomic<bool>* flag();  // lowered by the constructor
  // kExitTerminated after SIGTERM, else kExitInterrupted (SIGINT, or the flag raised otherwise).
  static int ExitCode();
};

// CLI11 check of a path option: an empty string is refused (it does not mean the default).
CLI::Validator NonEmptyPath();

// The subcommand's --help ends with one example command line (a shipped config where it takes one).
void SetExample(CLI::App* command, const std::string& example);

// What a command reads and so may never write, replace or remove, --force or not: the study file
// `config` (empty: the embedded study) and every file the study read (its cases_file).
std::vector<std::string> CommandInputs(const std::string& config, const Study& study);

// Opens `folder` and prints why not: kExitSuccess, or the exit code of its Status.
int OpenOutputFolderOrComplain(OutputFolder& folder, const OutputFolderOptions& options);
// The same for the folder `dir` of `command` reading `inputs` (CommandInputs), which writes `writes`.
int OpenOutputFolderOrComplain(OutputFolder& folder, const std::string& dir, const std::string& command, bool force,
                               const std::vector<std::string>& inputs, const std::vector<std::string>& writes);

// CheckOutputFile (reports/files/output_folder.h) for a single output file; prints why not.
int CheckOutputFileOrComplain(const std::string& path, const std::string& option,
                              const std::vector<std::string>& inputs, bool force, const std::string& content);

// kExitSuccess, kExitBadInput or kExitRuntimeFailure.
int ExitCodeOf(const Status& status);
// Prints "PREFIX: message" to `err` unless ok; returns ExitCodeOf(status).
int ReportStatus(const Status& status, const std::string& prefix = "perch", std::ostream& err = std::cerr);

}  // namespace perch
