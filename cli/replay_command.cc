// `perch replay PATH --sample I`: one record rerun exactly, as time series. PATH is a folder perch
// wrote (mc, a shard, merge, cases, sweep, rare --out: its own study.resolved.yaml and sample
// numbering) or a study file (its own Monte Carlo design or cases); sweeps/replay_source.h maps the
// index. Prints the contact state in round-trip digits, each criterion's margin and the verdict as
// perch cases words it; --records writes the runs as records.csv rows, to compare with the folder's.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "engine/core/format.h"
#include "engine/run.h"
#include "reports/forms/controller_state_fields.h"
#include "reports/forms/case_report.h"
#include "reports/files/records_csv.h"
#include "reports/files/trace_csv.h"
#include "sweeps/replay_source.h"

namespace perch {
namespace {

struct ReplayArguments {
  StudyOverrides overrides;  // --set, for the STUDY form
  std::string path;
  std::int64_t sample = -1;
  std::string controller;
  std::string out;
  std::string records;
  bool force = false;
};

// The CSV of controller k: --out itself for one controller, else BASE_<sample>_<controller>.csv.
std::string ReplayFile(const Study& study, const ReplayArguments& args, std::size_t k, std::size_t controllers) {
  if (!args.out.empty() && controllers == 1) return args.out;
  const std::string base = args.out.empty() ? DefaultOutputDir(study, "replay") + "/replay"
                                            : std::filesystem::path(args.out).replace_extension().string();
  return base + "_" + std::to_string(args.sample) + "_" + study.controllers[k].name + ".csv";
}

void PrintHeading(const ReplaySource& source, const ReplayArguments& args, const ReplaySample& sample) {
  const Study& study = source.study();
  std::printf("sample %lld of %s (%s; study %s, seed %llu, %llu samples)%s%s:", static_cast<long long>(args.sample),
              args.path.c_str(), ToString(source.kind()).c_str(), study.name.c_str(),
              static_cast<unsigned long long>(study.monte_carlo.seed),
              static_cast<unsigned long long>(source.sample_count()), sample.where.empty() ? "" : ", ",
              sample.where.c_str());
  for (PerturbationTarget t : source.columns()) {
    std::printf(" %s = %s", ToString(t).c_str(), FormatDouble(sample.perturbation[static_cast<std::size_t>(t)]).c_str());
  }
  std::printf("\n");
}

void PrintOutcome(const Study& study, std::size_t k, const RunResult& result, const std::string& file) {
  const Outcome& o = result.outcome;
  std::printf("%s: %s at t = %s s: %s\n", study.controllers[k].name.c_str(), ToString(o.kind).c_str(),
              FormatDouble(o.time_s).c_str(), VerdictText(result).c_str());
  std::printf("  state: x = %s m, z = %s m, theta = %s rad, U = %s m/s, W = %s m/s, q = %s rad/s; %lld steps\n",
              FormatDouble(o.state[kX]).c_str(), FormatDouble(o.state[kZ]).c_str(),
              FormatDouble(o.state[kPitch]).c_str(), FormatDouble(o.state[kU]).c_str(),
              FormatDouble(o.state[kW]).c_str(), FormatDouble(o.state[kQ]).c_str(), static_cast<long long>(o.steps));
  std::printf("  margins:");
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    const double m = result.verdict.margins[c];
    std::printf("%s %s %s %s", c == 0 ? "" : ",", ToString(Criterion(c)).c_str(),
                result.verdict.contact ? FormatDouble(m).c_str() : "-", UnitOf(Criterion(c)).c_str());
  }
  std::printf("\n  wrote %s\n", file.c_str());
}

// Controller k as the sample flew it: a sweep point's own (its gains), else the study's.
const ControllerSpec& ReplayedController(const ReplaySource& source, const ReplaySample& sample, std::size_t k) {
  return sample.controllers ? sample.controllers->at(k) : source.study().controllers[k];
}

// The chosen controllers among those the records hold; empty after printing why not.
std::vector<std::size_t> ReplayedControllers(const ReplaySource& source, const std::string& name) {
  const std::vector<std::size_t> chosen = ChosenControllersOrComplain(source.study(), name);
  if (name.empty() || chosen.empty()) return name.empty() ? source.controllers() : chosen;
  for (std::size_t k : source.controllers()) {
    if (k == chosen[0]) return chosen;
  }
  std::cerr << "perch: --controller " << name << ": the " << ToString(source.kind())
            << " records hold only " << source.study().controllers[source.controllers()[0]].name << "\n";
  return {};
}

int RunReplayCommand(const ReplayArguments& args) {
  ReplaySource source;
  if (Status s = source.Open(args.path, args.overrides); !s.ok()) return ReportStatus(s);
  if (!source.note().empty()) std::cerr << "perch: note: " << source.note() << "\n";
  ReplaySample sample;
  if (args.sample < 0) return ReportStatus(Status::BadInput("--sample " + std::to_string(args.sample) +
                                                            ". Violated constraint: sample >= 0"));
  if (Status s = source.Sample(static_cast<std::uint64_t>(args.sample), &sample); !s.ok()) return ReportStatus(s);
  const std::vector<std::size_t> controllers = ReplayedControllers(source, args.controller);
  if (controllers.empty()) return kExitBadInput;
  const Study& study = source.study();
  // Every output checked before anything runs: none may be an input (or inside the RUN_DIR).
  const std::vector<std::string> inputs = CommandInputs(args.path, study);
  std::vector<std::string> files = inputs;
  for (std::size_t k : controllers) {
    const std::string file = ReplayFile(study, args, k, controllers.size());
    const std::vector<std::string> states = StateNames(ReplayedController(source, sample, k).controller->States());
    const int code = CheckTableFileOrComplain(file, "--out", inputs, args.force, TraceCsv({}, states), TraceSchema(states));
    files.push_back(file);
    if (code != kExitSuccess) return code;
  }
  // The whole study's columns (those of its records.csv), the rows of the replayed controllers.
  const RecordsLayout study_layout = MakeRecordsLayout(study, source.columns());
  if (!args.records.empty()) {
    // --records may be neither an input nor one of the traces
    const int code = CheckTableFileOrComplain(args.records, "--records", files, args.force,
                                              RecordsCsvPreamble(study_layout), RecordsSchema(study_layout));
    if (code != kExitSuccess) return code;
  }
  PrintHeading(source, args, sample);
  Simulator simulator(study.simulation.solver);
  std::vector<RunResult> results;
  const RecordsLayout layout = SelectVariants(study_layout, controllers);
  for (std::size_t k : controllers) {
    std::vector<TraceRow> trace;
    const ControllerSpec& controller = ReplayedController(source, sample, k);
    const std::vector<std::string> states = StateNames(controller.controller->States());
    const RunResult result = RunOne(study, controller, sample.perturbation, sample.run_index, &simulator, &trace);
    const std::string file = ReplayFile(study, args, k, controllers.size());
    int code = EnsureParentOrComplain(file);
    if (code == kExitSuccess) code = WriteTableOrComplain(file, TraceCsv(trace, states), TraceSchema(states));
    if (code != kExitSuccess) return code;
    PrintOutcome(study, k, result, file);
    results.push_back(result);
  }
  if (!args.records.empty()) {
    std::string rows = RecordsCsvPreamble(study_layout);
    FormatRecordRows(layout, static_cast<std::uint64_t>(args.sample), {&sample.perturbation, 1}, results, &rows);
    int code = EnsureParentOrComplain(args.records);
    if (code == kExitSuccess) code = WriteTableOrComplain(args.records, rows, RecordsSchema(study_layout));
    if (code != kExitSuccess) return code;
  }
  return kExitSuccess;
}

}  // namespace

void AddReplayCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<ReplayArguments>();
  CLI::App* replay = app.add_subcommand(
      "replay", "Rerun one record exactly (same bits as its row) and write its time series per controller. PATH is "
                "a folder perch wrote (mc, a shard, merge, cases, sweep, rare --out), replayed with its own "
                "study.resolved.yaml (seed, samples and cases included) and its own sample numbering (a sweep's "
                "run = grid point x inner sample; rare's = importance draw); or a study file, for its own Monte "
                "Carlo design or cases (refused for a study with a sweep: section).");
  SetExample(replay, "perch replay runs/paper_mc --sample 17 --controller Mod   (writes the time series of sample 17)");
  replay->add_option("path", args->path, "Run folder (RUN_DIR) or study YAML file")->required();
  AddSetOption(replay, &args->overrides);
  AddIntegerOption(replay, "--sample", &args->sample, std::int64_t{0}, std::numeric_limits<std::int64_t>::max(),
                   "Sample index, as in the `sample` column of records.csv")
      ->required();
  replay->add_option("--controller", args->controller, "Only this controller (default: every recorded one)");
  replay->add_option("--out", args->out, "Output CSV (default perch-out/<study>/replay/replay_<sample>_<controller>.csv)")
      ->check(NonEmptyPath());
  replay->add_option("--records", args->records,
                     "Also write the replayed runs as records.csv rows (same columns as the folder's) to this file")
      ->check(NonEmptyPath());
  replay->add_flag("--force", args->force,
                   "Replace an existing --out or --records file that perch did not write (never an input)");
  commands->Add(replay, [args] { return RunReplayCommand(*args); });
}

}  // namespace perch
