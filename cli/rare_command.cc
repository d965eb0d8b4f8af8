// `perch rare CONFIG --controller NAME`: a rare failure probability of one controller by importance
// sampling (engine/rare_event.h), printed with its design points and an optional plain check; with
// --out, the folder of reports/files/rare_folder.h (rare.json, records.csv of every importance draw, the
// resolved study), which `perch replay DIR --sample I` replays draw by draw.
#include "cli/commands.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/exit_codes.h"
#include "engine/study/study_reader.h"
#include "engine/rare_event.h"
#include "reports/files/folder_identity.h"
#include "reports/files/rare_folder.h"
#include "reports/files/records_checkpoint.h"
#include "reports/files/records_csv.h"

namespace perch {
namespace {

struct RareArguments {
  std::string config, controller, out;
  StudyOverrides overrides;  // --set
  bool force = false;
  RareOptions options;
  std::int64_t samples = 2000, check_samples = 0;
};

void PrintEstimate(const RareResult& r) {
  const WeightedEstimate& e = r.importance;
  std::printf("  estimate %.4g  standard error %.3g  95%% interval [%.4g, %.4g]  (%lld samples, %lld failing, "
              "effective sample size %.0f)\n", e.probability, e.standard_error, e.lower, e.upper,
              static_cast<long long>(e.samples), static_cast<long long>(e.hits), e.effective_sample_size);
  if (r.zero_failure_bound) {
    std::printf("  no failing draw: the interval's upper end is the zero-failure bound, Clopper-Pearson 95%% on "
                "the %lld draws of the nominal component (plain Monte Carlo samples, none failing)\n",
                static_cast<long long>(r.nominal_draws));
  }
}

int RunRare(RareArguments args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  const int k = FindControllerOrComplain(study, args.controller);
  if (k < 0) return kExitBadInput;
  OutputFolder folder;  // checked and locked before the estimate runs
  if (!args.out.empty()) {
    OutputFolderOptions options;
    options.dir = args.out;
    options.command = "perch rare";
    options.force = args.force;
    options.remove_on_open = false;  // only once the estimate has accepted the study
    options.inputs = CommandInputs(args.config, study);
    options.writes = {kResolvedStudyFileName, kRecordsFileName, "records.schema.json", kRareFileName,
                      kIdentityFileName};
    if (const int code = OpenOutputFolderOrComplain(folder, options); code != kExitSuccess) return code;
  }
  args.options.samples = static_cast<std::uint64_t>(args.samples);
  args.options.check_samples = static_cast<std::uint64_t>(args.check_samples);
  // --out: every importance draw as a records.csv row, in index order (the sample column).
  std::vector<PerturbationTarget> columns;
  for (const PerturbationSpec& s : study.monte_carlo.perturbations) columns.push_back(s.target);
  const RecordsLayout study_layout = MakeRecordsLayout(study, columns);
  const RecordsLayout layout = SelectVariants(study_layout, {static_cast<std::size_t>(k)});
  std::string records = RecordsCsvPreamble(study_layout);
  if (!args.out.empty()) {
    args.options.on_block = [&](std::uint64_t first, std::span<const Perturbation> p, std::span<const RunResult> r) {
      FormatRecordRows(layout, first, p, r, &records);
    };
  }
  RareResult r;
  // Every failure exits 2, as before the Status (the sensitivities' kFailure included).
  if (Status estimated = EstimateRareFailure(study, static_cast<std::size_t>(k), args.options, &r); !estimated.ok()) {
    std::cerr << "perch: " << estimated.message << "\n";
    return kExitBadInput;
  }
  std::printf("%s: failure (%s) probability by importance sampling\n", r.controller.c_str(), args.options.criterion.c_str());
  std::printf("  design points (first failing full run along each criterion's worst-case direction, standard-normal "
              "units; the proposal mixes the nominal density with one component per point):\n");
  for (const RareResult::DesignPoint& p : r.design_points) {
    std::printf("    %-18s beta %.3f  direction", p.criterion.c_str(), p.beta);
    for (std::size_t d = 0; d < r.targets.size(); ++d) std::printf(" %s %+.3f", ToString(r.targets[d]).c_str(), p.direction[d]);
    std::printf("\n");
  }
  if (r.design_points.empty()) std::printf("    none within max beta: plain sampling\n");
  PrintEstimate(r);
  if (r.has_plain) {
    std::printf("  plain Monte Carlo check: %lld / %lld = %.4g  Clopper-Pearson 95%% [%.4g, %.4g]\n",
                static_cast<long long>(r.plain_failures), static_cast<long long>(r.plain_samples),
                static_cast<double>(r.plain_failures) / r.plain_samples, r.plain_lower, r.plain_upper);
  }
  if (args.out.empty()) return kExitSuccess;
  if (args.force) {
    if (Status s = folder.RemovePerchFiles(); !s.ok()) return ReportStatus(s);
  }
  if (Status s = WriteRareFolder(folder, study, RareJson(study, args.options, r), records, RecordsSchema(study_layout)); !s.ok()) {
    return ReportStatus(s);
  }
  std::printf("wrote %s/{rare.json,records.csv,records.schema.json,study.resolved.yaml,identity.json}\n", args.out.c_str());
  return kExitSuccess;
}

}  // namespace

void AddRareCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<RareArguments>();
  CLI::App* command = app.add_subcommand(
      "rare", "Estimate a rare failure probability of one controller by importance sampling: the proposal is shifted "
              "to the design point along the worst-case direction the contact sensitivities give; the estimate is "
              "unbiased under the study's own distributions, with its standard error and interval.");
  SetExample(command, "perch rare configs/rare_mod.yaml --controller Mod --out runs/rare_mod");
  command->add_option("config", args->config, "Study YAML file with monte_carlo.perturbations")->required();
  AddSetOption(command, &args->overrides);
  command->add_option("--controller", args->controller, "Controller name")->required();
  command->add_option("--criterion", args->options.criterion, "A criterion name, or `any` (default)");
  AddSamplesOption(command, &args->samples, std::int64_t{1} << 34, "Importance samples (default 2000)");
  AddIntegerOption(command, "--check-samples", &args->check_samples, std::int64_t{0}, std::int64_t{1} << 34,
                   "Plain Monte Carlo samples to run beside (default 0)");
  AddThreadsOption(command, &args->options.control.threads);
  command->add_option("--out", args->out,
                      "Also write DIR/rare.json (estimate and proposal), DIR/records.csv (every importance draw; "
                      "`perch replay DIR --sample I` reruns draw I) and DIR/study.resolved.yaml")
      ->check(NonEmptyPath());
  command->add_flag("--force", args->force,
                    "Replace perch's files in a non-empty --out folder (those its .perch-files lists; nothing else)");
  commands->Add(command, [args] { return RunRare(*args); });
}

}  // namespace perch
