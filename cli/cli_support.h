// What every subcommand shares: loading a study or saying why not, the default output folder,
// finding a controller by name, writing a file or saying why not, the plan's one-line summary and
// the exit code of a library's Status. Messages go to stderr as "perch: ...".
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "engine/core/status.h"
#include "engine/study_reader.h"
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

// Creates the parent folder of `file` when it has one, printing the error.
bool EnsureParentOrComplain(const std::string& file);

// The plan's one line of numbers, as printed before results.
std::string PlanSummary(const Study& study);

// The report's notices on stderr as "perch report: ...", unless quiet.
ReportOptions ReportOptionsFor(bool quiet);

// kExitSuccess, kExitBadInput or kExitRuntimeFailure.
int ExitCodeOf(const Status& status);
// Prints "PREFIX: message" to `err` unless ok; returns ExitCodeOf(status).
int ReportStatus(const Status& status, const std::string& prefix = "perch", std::ostream& err = std::cerr);

}  // namespace perch
