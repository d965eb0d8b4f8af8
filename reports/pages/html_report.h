// The report a person reads: DIR/index.html, built from what a perch mc or perch sweep run left in
// DIR (summary.json, sweep.json, run_info.json, study.resolved.yaml, figures/figures.json): summary
// tables, the figures, and the exact resolved config. Self-contained and offline: inline CSS, no
// script, images by relative path inside DIR, no external URL.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace perch {

struct HtmlReportStatus {
  bool figures_available = false;
  std::string figures_note;  // why figures are missing, or notes of the figure script
  std::string traces_note;   // why representative/paper traces are missing
};

// The text of DIR/index.html from DIR's results (MakeReport writes it). Bad input when DIR holds no
// readable result file, or one holds a value of the wrong type (naming the file and the key).
Status HtmlReport(const std::string& dir, const HtmlReportStatus& status, std::string* html);

// Reads and renders DIR's files without writing anything: HtmlReport's bad input, if any. perch
// report checks this first.
Status CheckHtmlReportInputs(const std::string& dir);

// `text` with &, <, >, " escaped.
std::string HtmlEscape(const std::string& text);

// The report pages' inline style sheet (index.html of mc, sweep and ablate).
const char* ReportStyle();

}  // namespace perch
