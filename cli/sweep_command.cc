// `perch sweep CONFIG`: the study's sweep (uniform, or --adaptive), its maps and, unless
// --no-report, the report (index.html) in the output folder.
#include "cli/commands.h"

#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/cli_command.h"
#include "cli/cli_support.h"
#include "cli/progress.h"
#include "engine/study/study.h"
#include "reports/files/folder_identity.h"
#include "reports/files/records_csv.h"
#include "reports/files/run_info.h"
#include "reports/pages/report_assets.h"
#include "reports/pages/report_assets.h"
#include "sweeps/sweep.h"
#include "sweeps/sweep_files.h"
#include "sweeps/sweep_memory.h"

namespace perch {
namespace {

struct SweepArguments {
  std::string config;
  StudyOverrides overrides;  // --set
  std::string out;
  bool adaptive = false;
  bool no_report = false;
  bool quiet = false;
  bool force = false;
  int threads = 0;
};

RunInfo SweepRunInfo(const Study& study, const SweepResult& result) {
  RunInfo info;
  info.command = "perch sweep";
  info.wall_seconds = result.wall_seconds;
  info.threads = result.threads;
  info.samples = result.samples;
  info.samples_run_now = result.samples;
  info.variants = study.controllers.size();
  info.interrupted = result.interrupted;
  if (result.seeded) info.sensitivity_seed_wall_seconds = result.seed.wall_seconds;  // included in wall_seconds
  info.max_rss_bytes = MaxResidentBytes();
  return info;
}

// The sweep's folder, checked, locked and (--force) cleared before anything runs.
int OpenSweepFolder(const SweepArguments& args, const Study& study, const std::string& dir, OutputFolder* folder) {
  std::vector<std::string> writes = {kResolvedStudyFileName, kIdentityFileName,        "records.csv",
                                     "records.schema.json",  "sweep.json",             "sweep_cells.csv",
                                     "sweep_cells.schema.json", "run_info.json"};
  if (!args.no_report) writes.insert(writes.end(), kReportNames.begin(), kReportNames.end());
  return OpenOutputFolderOrComplain(*folder, dir, "perch sweep", args.force, CommandInputs(args.config, study), writes);
}

// sweep.json and sweep_cells.csv (with its schema), row by row: a grid row's memory, not a grid's.
int WriteSweepFiles(OutputFolder& folder, const Study& study, const Grid& grid, const SweepOptions& options,
                    const SweepResult& result) {
  Status status = folder.Claim("sweep.json");
  if (status.ok()) status = WriteSweepJson(folder.Path("sweep.json"), study, grid, options, result);
  const std::string cells = "sweep_cells.csv";
  if (status.ok()) status = folder.WriteFile(SchemaSidecarPath(cells), TableSchemaJson(SweepCellsSchema(grid)));
  if (status.ok()) status = folder.Claim(cells);
  if (status.ok()) status = WriteSweepCellsCsv(folder.Path(cells), grid, result.maps, MapsLeftOut(grid, result));
  return ReportStatus(status);
}

int RunSweepCommand(const SweepArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  if (const int code = ReportStatus(RequireSweep(study)); code != kExitSuccess) return code;
  // Before the folder is touched: a grid that cannot fit is refused with its estimate.
  if (const int code = ReportStatus(CheckSweepMemory(study, 0)); code != kExitSuccess) return code;
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "sweep") : args.out;
  OutputFolder folder;
  if (const int code = OpenSweepFolder(args, study, dir, &folder); code != kExitSuccess) return code;
  // SIGINT and SIGTERM from here to the end of the runs: the sweep ends after its current block (a
  // signal while the grid is built stops it before its first).
  std::optional<StopOnSignals> signals;
  signals.emplace();
  const Grid grid(study, study.sweep);
  int code = ReportStatus(WriteStudyAndIdentity(folder, study));
  if (code == kExitSuccess) {
    code = WriteOrComplain(folder, "records.schema.json", TableSchemaJson(RecordsSchema(MakeRecordsLayout(study, grid.RecordColumns()))));
  }
  if (code != kExitSuccess) return code;
  if (const int code = ReportStatus(folder.Claim("records.csv")); code != kExitSuccess) return code;
  SweepOptions options;
  options.adaptive = args.adaptive;
  Progress progress(args.quiet);
  SetRunControl(&options.control, args.threads, &progress);
  options.records_path = folder.Path("records.csv");
  SweepResult result;
  const Status status = RunSweep(study, options, &result);
  signals.reset();
  if (!status.ok()) return ReportStatus(status);
  if (!result.seed_notice.empty()) std::cerr << "perch sweep: notice: " << result.seed_notice << "\n";
  for (std::size_t k = 0; result.seeded && k < study.controllers.size(); ++k) {
    if (result.seed.models[k]) continue;
    std::cerr << "perch sweep: " << study.controllers[k].name << ": no sensitivity seed (" << result.seed.notes[k]
              << "); it refined by the plain rule\n";
  }
  if (const int code = WriteSweepFiles(folder, study, grid, options, result); code != kExitSuccess) return code;
  if (const int code = ReportStatus(WriteRunInfo(folder, SweepRunInfo(study, result))); code != kExitSuccess) {
    return code;
  }
  if (!args.quiet) std::cout << SweepSummaryText(study, grid, options, result);
  return FinishResults(folder, {result.interrupted, "partial maps", "sweep.json", !args.no_report, args.quiet,
                                std::string("sweep.json,sweep_cells.csv,records.csv,*.schema.json,"
                                            "study.resolved.yaml,identity.json") +
                                    (args.no_report ? "" : ",index.html,figures/")});
}

}  // namespace

void AddSweepCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<SweepArguments>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Sweep one or two perturbation targets over the grid of the study's `sweep:` section (each point one "
               "deterministic run or an inner Monte Carlo), every controller with the same draws; writes the "
               "success-rate maps with intervals, contact-speed and |W| maps, the most-failing criterion and the 50% "
               "boundary (sweep.json, sweep_cells.csv), every run (records.csv) and the report (index.html).");
  SetExample(sweep, "perch sweep configs/sweep_u0_w0.yaml --adaptive --out runs/sweep_u0_w0");
  sweep->add_option("config", args->config, "Study YAML file with a sweep: section (e.g. configs/sweep_u0_z0.yaml)")
      ->required();
  AddSetOption(sweep, &args->overrides);
  sweep->add_flag("--adaptive", args->adaptive,
                  "Start from the coarse grid and refine only cells that are not settled (see sweep.refinement_levels); "
                  "unless sweep.seed_with_sensitivities is false, also cells that the success boundary linearised "
                  "from one sensitivity run per controller at the nominal point passes through");
  sweep->add_option("--out", args->out, "Output folder (default perch-out/<study name>/sweep)")->check(NonEmptyPath());
  sweep->add_flag("--force", args->force,
                  "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  AddThreadsOption(sweep, &args->threads);
  sweep->add_flag("--no-report", args->no_report, "Do not draw figures or write index.html");
  sweep->add_flag("--quiet", args->quiet, "No progress and no summary");
  commands->Add(sweep, [args] { return RunSweepCommand(*args); });
}

}  // namespace perch
