// `perch mc CONFIG`: a study's Monte Carlo batch into a run folder through the library entry point
// RunMonteCarloIntoFolder (reports/files/run_folder.h), then the printed summary and, unless --no-report,
// the report.
// Bare `perch` is this command on the embedded default study.
#pragma once

#include <cstdint>
#include <string>

#include "cli/cli_command.h"
#include "engine/monte_carlo.h"
#include "engine/study/study_reader.h"
#include "reports/files/run_folder.h"

namespace perch {

struct McArguments {
  std::string config;  // empty: the embedded default study
  std::string out;
  StudyOverrides overrides;  // --samples, --seed
  int threads = 0;
  bool quiet = false;
  double until_halfwidth = 0.0;
  std::int64_t max_samples = 10000000;
  bool resume = false;
  bool force = false;
  std::string shard;  // "K/N"
  bool no_report = false;  // --no-report: skip index.html and figures (reports/pages/report_assets.h)
  RecordsFormat records = RecordsFormat::kCsv;  // --records
};

int RunMcCommand(const McArguments& args, const CliContext& context);

}  // namespace perch
