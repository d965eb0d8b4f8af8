#include "cli/mc_command.h"
#include "cli/commands.h"

#include <iostream>
#include <limits>
#include <memory>
#include <thread>

#include "cli/cli_support.h"
#include "cli/progress.h"
#include "engine/core/hash.h"
#include "engine/monte_carlo.h"
#include "engine/mpi_ranks.h"
#include "reports/pages/report_assets.h"
#include "reports/files/run_folder.h"
#include "reports/files/shard_info.h"
#include "reports/forms/summary_report.h"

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

// A shard's statistics are only a part: shard.json says what the shard is, perch merge does the rest.
nlohmann::json ShardJson(const Study& study, const McOptions& options, const McRange& range,
                         const std::vector<PerturbationTarget>& columns, const SummaryProvenance& provenance,
                         std::uint64_t done) {
  ShardInfo shard;
  shard.shard = options.shard_index;
  shard.shards = options.shard_count;
  shard.first_sample = range.first;
  shard.end_sample = range.end;
  shard.complete = done == range.end;
  shard.study = study.name;
  for (const ControllerSpec& c : study.controllers) shard.controllers.push_back({c.name, c.type});
  shard.columns = columns;
  shard.provenance = provenance;
  return ToJson(shard);
}

nlohmann::json RunInfoJson(const Study& study, const McRunReport& report, const McRange& range, std::uint64_t start,
                           bool resumed, std::uint64_t dropped_bytes, int ranks) {
  const std::uint64_t ran = report.done - start;
  return {{"wall_seconds", report.wall_seconds},
          {"threads", report.threads},
          {"ranks", ranks},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"samples", report.done - range.first},
          {"samples_run_now", ran},
          {"resumed_from_sample", resumed ? nlohmann::json(start) : nlohmann::json(nullptr)},
          {"torn_bytes_dropped", dropped_bytes},
          {"runs_per_second",
           report.wall_seconds > 0 ? ran * study.controllers.size() / report.wall_seconds : 0.0},
          {"interrupted", report.interrupted},
          // getrusage's peak, summary and failures.csv included; under mpirun the writing rank's.
          {"max_rss_bytes", MaxResidentBytes()},
          {"max_rss_of", ranks > 1 ? "rank 0 (the rank that stores, summarises and writes)" : "this process"}};
}

// The lines printed above the statistics: a resume, and after them the --until-halfwidth verdict.
std::string SummaryLines(const McSummary& summary, const RunFolder& folder, const McRange& range,
                         const McOptions& options, const McRunReport& report) {
  std::string text = SummaryText(summary);
  if (folder.resumed()) {
    const std::uint64_t start = folder.start();
    text = "resumed at sample " + std::to_string(start) + " (" + std::to_string(start - range.first) +
           " samples were already done" +
           (folder.dropped_bytes() > 0 ? ", a torn chunk of " + std::to_string(folder.dropped_bytes()) + " bytes redone"
                                       : "") +
           (folder.redid_older_records() ? ", and from there on the records of an older perch, which counted invalid "
                                           "plants as solver failures, redone"
                                         : "") +
           ")\n" + text;
  }
  if (options.until_halfwidth > 0.0) {
    text += "until-halfwidth " + std::to_string(options.until_halfwidth) + ": " +
            (report.stopped_by_halfwidth ? "reached" : "NOT reached") + " after " + std::to_string(report.done) +
            " samples" +
            (report.stopped_by_halfwidth || report.interrupted
                 ? std::string()
                 : " (the --max-samples cap; summary.json: \"target_reached\": false; exit " +
                       std::to_string(kExitTargetNotReached) + ")") +
            "\n";
  }
  return text;
}

// Rank 0 prepares the folder (fresh, forced or resumed) and tells the others where to start.
Status OpenFolder(const RunFolderOptions& folder_options, const std::string& identity,
                  const McRange& range, McRanks& ranks, RunFolder* folder, McSummary* summary,
                  std::uint64_t* start, OutputFolder* output) {
  Status status;
  std::uint64_t shared[2] = {0, range.first};
  if (ranks.rank() == 0) {
    status = folder->Open(folder_options, identity, range.first, summary, output);
    shared[0] = static_cast<std::uint64_t>(status.code);
    shared[1] = folder->start();
  }
  ranks.Broadcast(shared, 2);
  *start = shared[1];
  if (ranks.rank() != 0) status.code = static_cast<StatusCode>(shared[0]);
  return status;
}

}  // namespace

McFolderResult RunMonteCarloIntoFolder(const Study& study, const McFolderOptions& folder_run) {
  McRanks single(false);
  McRanks& ranks = folder_run.run.ranks != nullptr ? *folder_run.run.ranks : single;
  McOptions options = folder_run.run;
  options.ranks = &ranks;
  McFolderResult outcome;
  const bool root = ranks.rank() == 0;
  outcome.writer = root;
  const auto fail = [&](const Status& status) {
    outcome.exit_code = root ? ReportStatus(status) : ExitCodeOf(status);
    return outcome;
  };
  McRange range;
  if (Status s = ResolveMcRange(study, options, &range); !s.ok()) return fail(s);
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  if (!MakeSampleSource(study, range.samples, &draw, &columns, &error)) return fail(Status::BadInput("invalid study: " + error));
  const std::string config_hash = ConfigHash(study.resolved_yaml);
  RunFolder folder(study, columns);
  McSummary summary(study);
  std::uint64_t start = range.first;
  OutputFolder own_output;
  OutputFolder* output = folder_run.output != nullptr ? folder_run.output : &own_output;
  if (options.shard_count > 0 && !KeepsEveryRow(folder_run.folder.records)) {
    return fail(Status::BadInput("--shard with --records " + ToString(folder_run.folder.records) +
                                 ": perch merge rebuilds the statistics from every shard's rows. Use --records csv "
                                 "or csv.zst for shards"));
  }
  const std::string identity = RunIdentity(config_hash, study.input_files, range, options, folder_run.folder.records);
  if (Status s = OpenFolder(folder_run.folder, identity, range, ranks, &folder, &summary, &start, output);
      !s.ok()) {
    return fail(s);
  }
  Progress progress("perch mc " + study.name, range.end, folder_run.quiet || !root);
  const McRunReport report = RunMonteCarlo(study, options, range, start, draw, &folder, &summary,
                                           [&](std::uint64_t next) { progress.Update(next); });
  if (!root) return outcome;  // rank 0 writes the files
  progress.Finish(report.done);
  if (report.failed || !folder.Close(&error)) {
    const std::string message = report.failed ? report.error : error;
    if (ranks.size() > 1) {
      std::cerr << "perch: " << message << "\n";
      ranks.Abort(kExitRuntimeFailure);  // the other ranks would wait for rank 0 forever
    }
    return fail(Status::Failure(message));
  }
  // The envelope from contacts.bin; a shard's failures.csv is perch merge's to write.
  if (Status s = FinishSummary(output, study, options.shard_count == 0, &summary); !s.ok()) return fail(s);
  SummaryProvenance provenance;
  provenance.config_hash = config_hash;
  provenance.engine_version = folder_run.engine_version;
  provenance.seed = study.monte_carlo.seed;
  provenance.sampler = range.cases_only ? "cases" : ToString(study.monte_carlo.sampler);
  provenance.samples_requested = range.samples;
  provenance.complete = !report.interrupted;
  nlohmann::json results;
  std::string name = "summary.json";
  if (options.shard_count > 0) {
    name = "shard.json";
    results = ShardJson(study, options, range, columns, provenance, report.done);
  } else {
    results = SummaryJson(summary, provenance);
    if (options.until_halfwidth > 0.0) {
      // Beside "complete": a run can be whole (complete) and still not have met its target.
      results["target_reached"] = report.stopped_by_halfwidth;
      results["until_halfwidth"] = {{"target", options.until_halfwidth},
                                    {"max_samples", options.max_samples},
                                    {"samples_used", report.done}};
    }
  }
  const nlohmann::json info =
      RunInfoJson(study, report, range, start, folder.resumed(), folder.dropped_bytes(), ranks.size());
  if (Status s = folder.WriteResults(name, results, info); !s.ok()) return fail(s);
  outcome.interrupted = report.interrupted;
  outcome.samples_done = report.done;
  outcome.resumed_from = start;
  outcome.summary_text = SummaryLines(summary, folder, range, options, report);
  outcome.exit_code = report.interrupted ? StopOnSignals::ExitCode()
                      : options.until_halfwidth > 0.0 && !report.stopped_by_halfwidth ? kExitTargetNotReached
                                                                                      : kExitSuccess;
  return outcome;
}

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

int RunMcCommand(const McArguments& args, const CliContext& context) {
  // MPI only when an MPI launcher started us (engine/mpi_ranks.h); rank 0 alone reports.
  McRanks ranks;
  if (!ranks.error().empty()) {
    std::cerr << "perch: MPI: " << ranks.error() << "\n";
    return kExitRuntimeFailure;
  }
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, {args.samples, args.seed})) return kExitBadInput;
  // --until-halfwidth draws from a design of --max-samples samples (engine/monte_carlo.h): the
  // resolved study says so, so that `perch replay` of the folder reaches every sample it ran.
  if (args.until_halfwidth > 0.0 && study.has_monte_carlo_perturbations() &&
      !LoadStudyOrComplain(args.config, &study, {args.max_samples, args.seed})) {
    return kExitBadInput;
  }
  if (args.samples >= 0 && !study.has_monte_carlo_perturbations()) {
    std::cerr << "perch: --samples: the study has no monte_carlo.perturbations; its " << study.cases.size()
              << " cases are the samples\n";
    return kExitBadInput;
  }
  McFolderOptions run;
  McOptions& options = run.run;
  options.threads = args.threads;
  options.until_halfwidth = args.until_halfwidth;
  options.max_samples = static_cast<std::uint64_t>(args.max_samples);
  options.stop = StopOnSignals::flag();
  options.ranks = &ranks;
  if (!args.shard.empty() && !ParseShard(args.shard, &options.shard_index, &options.shard_count)) {
    std::cerr << "perch: --shard " << args.shard << ". Violated constraint: K/N with 1 <= K <= N\n";
    return kExitBadInput;
  }
  const std::string out_dir = args.out.empty() ? DefaultOutputDir(study, "mc") : args.out;
  const bool reporting = !args.no_report && options.shard_count == 0;
  run.folder = {out_dir, args.resume, args.force, CommandInputs(args.config, study), {}, args.records};
  run.folder.writes = {options.shard_count > 0 ? "shard.json" : "summary.json"};
  if (reporting) run.folder.writes.insert(run.folder.writes.end(), kReportNames.begin(), kReportNames.end());
  OutputFolder output;  // held (locked) through the report
  run.output = &output;
  run.quiet = args.quiet;
  run.engine_version = context.engine_version;
  McFolderResult result;
  {
    StopOnSignals signals;  // during the run only: Ctrl-C in the report ends perch as usual
    result = RunMonteCarloIntoFolder(study, run);
  }
  const bool written = result.exit_code == kExitSuccess || result.exit_code == kExitInterrupted ||
                       result.exit_code == kExitTerminated || result.exit_code == kExitTargetNotReached;
  if (!written) return result.exit_code;
  if (!args.quiet && result.writer) {
    std::cout << PlanSummary(study) << result.summary_text;
    const std::string records = RecordsFileName(args.records);
    std::cout << (result.interrupted ? "INTERRUPTED: partial results (" : "wrote ") << out_dir << "/{"
              << (records.empty() ? "" : records + "," + SchemaSidecarPath(records) + ",")
              << (options.shard_count > 0 ? "contacts.bin,shard.json,"  // perch merge writes the rest
                                          : "contacts.bin,summary.json,failures.csv,failures.schema.json,")
              << "run_info.json,study.resolved.yaml}"
              << (result.interrupted ? ", marked incomplete)" : "") << "\n";
  }
  // The report of a whole, finished run (a shard has no summary.json until perch merge).
  if (reporting && result.writer && !result.interrupted) {
    if (Status s = MakeReport(output, ReportOptionsFor(args.quiet)); !s.ok()) {
      std::cerr << "perch: " << s.message << "\n";
      return kExitRuntimeFailure;  // from the files this run just wrote: never the user's input
    }
    if (!args.quiet) std::cout << "wrote " << out_dir << "/index.html\n";
  }
  return result.exit_code;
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
  AddIntegerOption(command, "--samples", &mc->samples, std::int64_t{1}, std::int64_t{1} << 40,
                   "Number of samples (replaces monte_carlo.samples)");
  AddIntegerOption<std::uint64_t>(
      command, "--seed", [mc](std::uint64_t seed) { mc->seed = seed; }, 0, std::numeric_limits<std::uint64_t>::max(),
      "Master seed, 0 to 2^64 - 1 (replaces monte_carlo.seed)");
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
