// `perch sweep CONFIG`: the study's sweep (uniform, or --adaptive), its maps and, unless
// --no-report, the report (index.html) in the output folder.
#include "cli/commands.h"

#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_command.h"
#include "cli/cli_support.h"
#include "cli/progress.h"
#include "engine/study.h"
#include "reports/files/records_csv.h"
#include "reports/pages/report_assets.h"
#include "sweeps/sweep.h"

namespace perch {
namespace {

struct SweepArguments {
  std::string config;
  std::string out;
  bool adaptive = false;
  bool no_report = false;
  bool quiet = false;
  bool force = false;
  int threads = 0;
};

// The sweep's folder, checked, locked and (--force) cleared before anything runs.
int OpenSweepFolder(const SweepArguments& args, const Study& study, const std::string& dir, OutputFolder* folder) {
  std::vector<std::string> writes = {"study.resolved.yaml", "records.csv", "records.schema.json", "sweep.json",
                                     "sweep_cells.csv", "sweep_cells.schema.json", "run_info.json"};
  if (!args.no_report) writes.insert(writes.end(), kReportNames.begin(), kReportNames.end());
  return OpenOutputFolderOrComplain(*folder, dir, "perch sweep", args.force, CommandInputs(args.config, study), writes);
}

int RunSweepCommand(const SweepArguments& args, const CliContext& context) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study)) return kExitBadInput;
  if (!study.sweep.enabled()) {
    std::cerr << "perch: invalid study: " << study.source
              << ": the study has no sweep. Expected a `sweep:` section with `axes:`\n";
    return kExitBadInput;
  }
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "sweep") : args.out;
  OutputFolder folder;
  if (const int code = OpenSweepFolder(args, study, dir, &folder); code != kExitSuccess) return code;
  std::string error;
  const Grid grid(study, study.sweep);
  if (!WriteOrComplain(folder, "study.resolved.yaml", study.resolved_yaml) ||
      !WriteOrComplain(folder, "records.schema.json", TableSchemaJson(RecordsSchema(grid.RecordColumns())))) {
    return kExitRuntimeFailure;
  }
  if (!folder.Claim("records.csv", &error)) return ReportStatus(Status::Failure(error));
  SweepOptions options;
  options.adaptive = args.adaptive;
  options.threads = args.threads;
  Progress progress(args.quiet);
  options.progress = &progress;
  options.records_path = folder.Path("records.csv");
  options.stop = StopOnSignals::flag();
  (void)context;
  SweepResult result;
  bool ok = false;
  {
    StopOnSignals signals;  // SIGINT and SIGTERM: the sweep ends after its current block
    ok = RunSweep(study, options, &result, &error);
  }
  if (!ok) {
    std::cerr << "perch: " << error << "\n";
    return kExitRuntimeFailure;
  }
  if (!result.seed_notice.empty()) std::cerr << "perch sweep: notice: " << result.seed_notice << "\n";
  for (std::size_t k = 0; result.seeded && k < study.controllers.size(); ++k) {
    if (result.seed.models[k]) continue;
    std::cerr << "perch sweep: " << study.controllers[k].name << ": no sensitivity seed (" << result.seed.notes[k]
              << "); it refined by the plain rule\n";
  }
  nlohmann::json info = {{"wall_seconds", result.wall_seconds}, {"threads", result.threads},
                         {"samples", result.samples}, {"runs", result.samples * study.controllers.size()},
                         {"interrupted", result.interrupted}};
  if (result.seeded) info["sensitivity_seed_wall_seconds"] = result.seed.wall_seconds;  // included in wall_seconds
  if (!WriteOrComplain(folder, "sweep.json", SweepJson(study, grid, options, result).dump(1) + "\n") ||
      !WriteTableOrComplain(folder, "sweep_cells.csv", SuccessMapsCsv(grid, result.maps), SweepCellsSchema(grid)) ||
      !WriteOrComplain(folder, "run_info.json", info.dump(2) + "\n")) {
    return kExitRuntimeFailure;
  }
  if (!args.quiet) std::cout << SweepSummaryText(study, grid, options, result);
  if (result.interrupted) {
    std::cerr << "perch: INTERRUPTED: partial maps in " << dir << " (sweep.json says \"complete\": false)\n";
    return StopOnSignals::ExitCode();
  }
  if (!args.no_report) {
    const ReportOptions report = ReportOptionsFor(args.quiet);
    if (Status s = MakeReport(folder, report); !s.ok()) {
      std::cerr << "perch: " << s.message << "\n";
      return kExitRuntimeFailure;  // from the files this run just wrote: never the user's input
    }
  }
  if (!args.quiet) {
    std::cout << "wrote " << dir << "/{sweep.json,sweep_cells.csv,records.csv,*.schema.json,study.resolved.yaml"
              << (args.no_report ? "" : ",index.html,figures/") << "}\n";
  }
  return kExitSuccess;
}

}  // namespace

void AddSweepCommand(CLI::App& app, const CliContext& context, CommandList* commands) {
  auto args = std::make_shared<SweepArguments>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Sweep one or two perturbation targets over the grid of the study's `sweep:` section (each point one "
               "deterministic run or an inner Monte Carlo), every controller with the same draws; writes the "
               "success-rate maps with intervals, contact-speed and |W| maps, the most-failing criterion and the 50% "
               "boundary (sweep.json, sweep_cells.csv), every run (records.csv) and the report (index.html).");
  SetExample(sweep, "perch sweep configs/sweep_u0_w0.yaml --adaptive --out runs/sweep_u0_w0");
  sweep->add_option("config", args->config, "Study YAML file with a sweep: section (e.g. configs/sweep_u0_z0.yaml)")
      ->required();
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
  commands->Add(sweep, [args, context] { return RunSweepCommand(*args, context); });
}

}  // namespace perch
