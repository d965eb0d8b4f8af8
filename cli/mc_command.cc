#include "cli/mc_command.h"
#include "cli/commands.h"

#include <iostream>
#include <limits>
#include <optional>
#include <memory>

#include "cli/cli_support.h"
#include "cli/progress.h"
#include "engine/monte_carlo.h"
#include "engine/mpi_ranks.h"
#include "engine/study_overrides.h"
#include "reports/files/run_folder.h"
#include "reports/files/shard_info.h"
#include "reports/forms/summary_report.h"
#include "reports/pages/report_assets.h"
#include "reports/pages/report_assets.h"

namespace perch {
namespace {

// "K/N" with 1 <= K <= N < 2^31, both decimal (engine/core/format.h); false otherwise.
bool ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  std::int64_t k = 0, n = 0;
  std::string why;
  if (!ParseInteger(std::string_view(text).substr(0, slash), &k, &why) ||
      !ParseInteger(std::string_view(text).substr(slash + 1), &n, &why) || k < 1 || k > n ||
      n > std::numeric_limits<int>::max()) {
    return false;
  }
  *index = static_cast<int>(k);
  *count = static_cast<int>(n);
  return true;
}

// The lines printed above the statistics: a resume, and after them the --until-halfwidth verdict.
std::string SummaryLines(const McFolderSummary& run, double until_halfwidth) {
  std::string text = run.summary_text;
  if (run.resumed) {
    const std::uint64_t start = run.resumed_from;
    text = "resumed at sample " + std::to_string(start) + " (" + std::to_string(start - run.range.first) +
           " samples were already done" +
           (run.dropped_bytes > 0 ? ", a torn chunk of " + std::to_string(run.dropped_bytes) + " bytes redone" : "") +
           (run.redid_older_records ? ", and from there on the records of an older perch, which counted invalid "
                                      "plants as solver failures, redone"
                                    : "") +
           ")\n" + text;
  }
  if (until_halfwidth > 0.0) {
    text += "until-halfwidth " + std::to_string(until_halfwidth) + ": " +
            (run.stopped_by_halfwidth ? "reached" : "NOT reached") + " after " + std::to_string(run.samples_done) +
            " samples" +
            (run.stopped_by_halfwidth || run.interrupted
                 ? std::string()
                 : " (the --max-samples cap; summary.json: \"target_reached\": false; exit " +
                       std::to_string(kExitTargetNotReached) + ")") +
            "\n";
  }
  return text;
}

}  // namespace

// --records csv | csv.zst | failures | none, from the format's name table.
void AddRecordsOption(CLI::App* command, RecordsFormat* format) {
  command
      ->add_option_function<std::string>(
          "--records",
          [format](const std::string& name) {
            if (!FromString(name, format)) {
              ThrowOptionError("--records", name, "expected one of " + EnumNameList<RecordsFormat>());
            }
          },
          "What the run keeps per sample: csv (records.csv, every row; default), csv.zst (records.csv.zst: every row, "
          "zstd-compressed per chunk, resumable; pandas reads it), failures (failing_records.csv: the rows with "
          "success = 0 only) or none. The statistics are the same for all four; --resume, --shard and the report's "
          "record figures need csv or csv.zst")
      ->type_name("FORMAT");
}

namespace {

// The study of `perch mc`, with --samples and --seed applied; kExitSuccess or the exit code printed why.
int LoadMcStudy(const McArguments& args, Study* study) {
  if (!LoadStudyOrComplain(args.config, study, args.overrides)) return kExitBadInput;
  // --until-halfwidth draws from a design of --max-samples samples (engine/monte_carlo.h): the
  // resolved study says so, so that `perch replay` of the folder reaches every sample it ran.
  if (args.until_halfwidth > 0.0 && study->has_monte_carlo_perturbations()) {
    if (const int code = ReportStatus(ApplyOverrides({args.max_samples, std::nullopt, {}}, study)); code != kExitSuccess) {
      return code;
    }
  }
  if (args.overrides.samples >= 0 && !study->has_monte_carlo_perturbations()) {
    std::cerr << "perch: --samples: the study has no monte_carlo.perturbations; its " << study->cases.size()
              << " cases are the samples\n";
    return kExitBadInput;
  }
  return kExitSuccess;
}

// What `perch mc` prints after a run that wrote its files: the plan, the statistics and the list.
void PrintMcResults(const McArguments& args, const Study& study, const McFolderSummary& run, bool sharded,
                    const std::string& out_dir) {
  std::cout << PlanSummary(study) << SummaryLines(run, args.until_halfwidth);
  const std::string records = RecordsFileName(args.records);
  std::cout << (run.interrupted ? "INTERRUPTED: partial results (" : "wrote ") << out_dir << "/{"
            << (records.empty() ? "" : records + "," + SchemaSidecarPath(records) + ",")
            << (sharded ? "contacts.bin,shard.json,"  // perch merge writes the rest
                        : "contacts.bin,summary.json,failures.csv,failures.schema.json,")
            << "run_info.json,study.resolved.yaml,identity.json}" << (run.interrupted ? ", marked incomplete)" : "")
            << "\n";
}

}  // namespace

int RunMcCommand(const McArguments& args, const CliContext& context) {
  // MPI only when an MPI launcher started us (engine/mpi_ranks.h); rank 0 alone reports.
  McRanks ranks;
  if (!ranks.error().empty()) {
    std::cerr << "perch: MPI: " << ranks.error() << "\n";
    return kExitRuntimeFailure;
  }
  Study study;
  if (const int code = LoadMcStudy(args, &study); code != kExitSuccess) return code;
  McFolderOptions run;
  McOptions& options = run.run;
  options.until_halfwidth = args.until_halfwidth;
  options.max_samples = static_cast<std::uint64_t>(args.max_samples);
  options.ranks = &ranks;
  if (!args.shard.empty() && !ParseShard(args.shard, &options.shard_index, &options.shard_count)) {
    std::cerr << "perch: --shard " << args.shard << ". Violated constraint: K/N with 1 <= K <= N\n";
    return kExitBadInput;
  }
  const bool sharded = options.shard_count > 0;
  const std::string out_dir = args.out.empty() ? DefaultOutputDir(study, "mc") : args.out;
  const bool reporting = !args.no_report && !sharded;
  run.folder = {out_dir, args.resume, args.force, CommandInputs(args.config, study), {}, args.records};
  run.folder.writes = {sharded ? "shard.json" : "summary.json"};
  if (reporting) run.folder.writes.insert(run.folder.writes.end(), kReportNames.begin(), kReportNames.end());
  OutputFolder output;  // held (locked) through the report
  run.output = &output;
  run.engine_version = context.engine_version;
  Progress progress(args.quiet);
  SetRunControl(&options.control, args.threads, &progress);
  McFolderSummary result;
  Status status;
  {
    StopOnSignals signals;  // during the run only: Ctrl-C in the report ends perch as usual
    status = RunMonteCarloIntoFolder(study, run, &result);
  }
  const bool written = status.ok() || status.code == StatusCode::kStopped ||
                       status.code == StatusCode::kTargetNotReached;
  if (!written) {
    if (!result.writer) return ExitCodeOf(status);
    const int code = ReportStatus(status);
    if (result.ran && ranks.size() > 1) ranks.Abort(code);  // the other ranks would wait for rank 0 forever
    return code;
  }
  if (!args.quiet && result.writer) PrintMcResults(args, study, result, sharded, out_dir);
  // The report of a whole, finished run (a shard has no summary.json until perch merge).
  if (reporting && result.writer && !result.interrupted) {
    if (const int code = MakeReportOrComplain(output, args.quiet); code != kExitSuccess) return code;
    if (!args.quiet) std::cout << "wrote " << out_dir << "/index.html\n";
  }
  return result.writer ? ExitCodeOf(status) : kExitSuccess;
}

void AddMcCommand(CLI::App& app, const CliContext& context, CommandList* commands) {
  auto mc = std::make_shared<McArguments>();
  CLI::App* command = app.add_subcommand(
      "mc", "Monte Carlo batch: every sample of the study's monte_carlo design (or its cases) through every "
            "controller with the same perturbations; prints success rates with intervals, failures per criterion, "
            "the contact envelope and the paired comparison; writes records.csv, summary.json, run_info.json and the "
            "resolved study. Ctrl-C (SIGINT) or SIGTERM stops after the current block, keeps what is done, marks it "
            "incomplete and exits 130 or 143.");
  SetExample(command, "perch mc configs/paper_mc.yaml --samples 2000 --threads 2 --out runs/paper_mc");
  command->add_option("config", mc->config, "Study YAML file (e.g. configs/paper_mc.yaml)")->required();
  AddOverrideOptions(command, &mc->overrides);
  AddThreadsOption(command, &mc->threads);
  command->add_option("--out", mc->out, "Output folder (default perch-out/<study name>/mc)")->check(NonEmptyPath());
  AddNumberOption(command, "--until-halfwidth", &mc->until_halfwidth, 1e-6, 0.5,
                      "Keep adding samples, in index order, until every variant's 95% Wilson interval is "
                      "narrower than +-H (checked after each block of 1024 samples). Stopping at --max-samples "
                      "without reaching it writes every file but exits 4 (summary.json: \"target_reached\": false)");
  AddIntegerOption(command, "--max-samples", &mc->max_samples, std::int64_t{1}, std::int64_t{1} << 40,
                   "Cap for --until-halfwidth (default 10000000)");
  AddRecordsOption(command, &mc->records);
  command->add_flag("--quiet", mc->quiet, "No progress and no table");
  command->add_flag("--no-report", mc->no_report, "Do not draw figures or write index.html at the end");
  CLI::Option* resume = command->add_flag("--resume", mc->resume,
                    "Continue the run in the output folder from its last intact records chunk (a torn chunk is "
                    "redone); the study and options must be the same. Starts the run when the folder is empty");
  command->add_flag("--force", mc->force,
                    "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)")
      ->excludes(resume);
  command->add_option("--shard", mc->shard,
                      "Run only shard K of N (1 <= K <= N, contiguous sample ranges) and write a shard folder; "
                      "join the N folders with `perch merge`");
  commands->Add(command, [mc, context] { return RunMcCommand(*mc, context); });
}

}  // namespace perch
