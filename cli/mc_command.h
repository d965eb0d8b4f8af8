// `perch mc CONFIG`: a study's Monte Carlo batch into a run folder (reports/files/run_folder.h) through the
// library run of engine/monte_carlo.h, then the printed summary and, unless --no-report, the report.
// Bare `perch` is this command on the embedded default study.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "cli/cli_command.h"
#include "engine/monte_carlo.h"
#include "reports/files/run_folder.h"

namespace perch {

struct McArguments {
  std::string config;  // empty: the embedded default study
  std::string out;
  std::int64_t samples = -1;
  std::optional<std::uint64_t> seed;  // --seed; none: the study's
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

// The glue of `perch mc`: a Monte Carlo run (engine/monte_carlo.h) into a run folder
// (reports/files/run_folder.h), the folder opened on rank 0, progress on stderr; errors printed by rank 0.
struct McFolderOptions {
  McOptions run;
  RunFolderOptions folder;
  OutputFolder* output = nullptr;  // opened on rank 0 and kept (locked) for the report; null: one of its own
  bool quiet = false;  // no progress
  std::string engine_version;
};
struct McFolderResult {
  int exit_code = 0;
  bool writer = true;  // this process wrote the files (rank 0): it prints the summary
  bool interrupted = false;
  std::uint64_t samples_done = 0;  // one past the last sample written (absolute index)
  std::uint64_t resumed_from = 0;  // first sample this invocation ran (0 unless resumed)
  std::string summary_text;
};
McFolderResult RunMonteCarloIntoFolder(const Study& study, const McFolderOptions& options);

int RunMcCommand(const McArguments& args, const CliContext& context);


}  // namespace perch
