// What every subcommand shares: loading a study or saying why not, the default output folder,
// finding a controller by name, writing a file or saying why not, the plan's one-line summary and
// the exit code of a library's Status. Messages go to stderr as "perch: ...".
#pragma once

#include <atomic>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/exit_codes.h"
#include "engine/core/status.h"
#include "engine/study_reader.h"
#include "reports/output_folder.h"
#include "reports/report_assets.h"

namespace perch {

// Where results go without --out: perch-out/<study name>/<leaf> (no leaf: perch-out/<study name>).
std::string DefaultOutputDir(const Study& study, const std::string& leaf = "");

// Loads `config` (empty: the embedded default study); on failure prints "PREFIX: invalid study: ..."
// to `err`.
bool LoadStudyOrComplain(const std::string& config, Study* study, const StudyOverrides& overrides = {},
                         const std::string& prefix = "perch", std::ostream& err = std::cerr);

// The index of controller `name` (empty: `fallback`), or -1 after printing why.
int FindControllerOrComplain(const Study& study, const std::string& name, int fallback = 0);

// Every controller's index (empty `name`), or the one `name` names; empty after printing why not.
std::vector<std::size_t> ChosenControllersOrComplain(const Study& study, const std::string& name);

// WriteFileAtomically, printing the error.
bool WriteOrComplain(const std::string& path, const std::string& content);

// OutputFolder::WriteFile of `name` (relative to the folder), printing the error.
bool WriteOrComplain(OutputFolder& folder, const std::string& name, const std::string& content);

// Creates the parent folder of `file` when it has one, printing the error.
bool EnsureParentOrComplain(const std::string& file);

// The plan's one line of numbers, as printed before results.
std::string PlanSummary(const Study& study);

// The report's notices on stderr as "perch report: ...", unless quiet.
ReportOptions ReportOptionsFor(bool quiet);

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

// Opens `folder` and prints why not: kExitSuccess, or the exit code of its Status.
int OpenOutputFolderOrComplain(OutputFolder& folder, const OutputFolderOptions& options);
// The same for the folder `dir` of `command` reading the study `config`, which writes `writes`.
int OpenOutputFolderOrComplain(OutputFolder& folder, const std::string& dir, const std::string& command, bool force,
                               const std::string& config, const std::vector<std::string>& writes);

// CheckOutputFile (reports/output_folder.h) for a single output file; prints why not.
int CheckOutputFileOrComplain(const std::string& path, const std::string& option,
                              const std::vector<std::string>& inputs, bool force, const std::string& content);

// kExitSuccess, kExitBadInput or kExitRuntimeFailure.
int ExitCodeOf(const Status& status);
// Prints "PREFIX: message" to `err` unless ok; returns ExitCodeOf(status).
int ReportStatus(const Status& status, const std::string& prefix = "perch", std::ostream& err = std::cerr);

}  // namespace perch
