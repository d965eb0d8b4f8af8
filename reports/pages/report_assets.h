// Everything a report needs beyond the run's own files, and the report itself: representative
// trajectories (the first success and the first failure of each controller in records.csv, rerun
// bit for bit with their time series), the runs behind the paper's figures (nominal plan, open
// loop, GTC and Mod on Cases 1 and 2), the figures (reports/pages/figures.py, matplotlib), then
// index.html (reports/pages/html_report.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "reports/files/output_folder.h"

namespace perch {

struct ReportOptions {
  // Told what the report is doing that takes a while (drawing the figures); empty: nobody is told.
  std::function<void(const std::string& line)> notice;
};

// The top-level names a report writes into its run folder (OutputFolderOptions::writes).
inline const std::vector<std::string> kReportNames = {"index.html", "figures/", "traces/", "paper/"};

// Ok when DIR holds results a report is made of (summary.json, sweep.json or tune.json); else bad
// input saying so.
Status HasReportableResults(const std::string& dir);

// Ok when DIR's result files can be read for a report: records.csv (if any) a regular file (a FIFO
// would hang the traces and the figure script) and no JSON value of the wrong type
// (CheckHtmlReportInputs); else bad input naming the file and key. Nothing is written.
Status CheckReportInputs(const std::string& dir);

// Builds DIR/{traces,paper,figures}/ and DIR/index.html from the results in `folder` (opened by
// the caller; every file is recorded in its manifest, so a later --force removes the report too).
// Missing Python or matplotlib is not an error: the page then says that figures are unavailable.
// Bad input when DIR holds no results (or one of them is not as perch wrote it); a failure when a
// file cannot be written.
Status MakeReport(OutputFolder& folder, const ReportOptions& options);

// The figure script perch runs, first found of: $PERCH_FIGURES_SCRIPT (overrides all), an installed
// perch's <exe dir>/../share/perch/figures.py, the build tree's copy. `origin` says which
// ("PERCH_FIGURES_SCRIPT", "installed", "build tree"; "missing": none is there, `path` is the build
// tree's), for `perch --version`.
struct FiguresScript {
  std::string path;
  std::string origin;
};
FiguresScript LocateFiguresScript();
std::string FiguresScriptPath();
// The interpreter: $PERCH_PYTHON, else /usr/bin/python3 (Debian's, where python3-matplotlib lives),
// else python3 on PATH.
std::string PythonInterpreter();

}  // namespace perch
