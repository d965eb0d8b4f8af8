// `perch gate`: runs a study's gate (fixed seed, common random numbers) and judges its controller
// variants against a stored baseline (--baseline FILE) and/or a candidate against a reference
// variant named in the study's `gate:` section, or writes a new baseline (--update-baseline FILE).
// Exit codes: 0 within bounds (or baseline written), 1 a regression (with its table), 2 bad input
// (study, missing, corrupted or mismatched baseline), 3 I/O failure, 130 interrupted.
#pragma once

#include <atomic>
#include <iosfwd>
#include <string>

#include "cli/cli_command.h"
#include "engine/study/study.h"
#include "engine/study/study_reader.h"

namespace perch {

struct GateArguments {
  std::string config;           // study YAML
  StudyOverrides overrides;     // --set
  std::string baseline;         // compare against this baseline file
  std::string update_baseline;  // write a baseline here instead of comparing
  bool counts_only = false;     // with update_baseline: keep counts, not per-sample outcomes
  std::string report;           // also write the verdict table as JSON here
  bool force = false;           // replace a --report or --update-baseline file perch did not write
  int threads = 0;              // 0: all cores
};

// The whole command; the table goes to `out`, errors to `err`.
int RunGate(const GateArguments& args, const std::string& engine_version, const std::atomic<bool>* stop,
            std::ostream& out, std::ostream& err);

}  // namespace perch
