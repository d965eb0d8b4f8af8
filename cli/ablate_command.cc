// `perch ablate CONFIG --controller NAME [--factorial]`: the named variant under each modelling
// choice perch offers (sweeps/ablation.h), one choice changed at a time or every combination, on the
// same samples; writes ablation.json, the study it ran (study.resolved.yaml, the variants as its
// controllers), run_info.json and, unless --no-report, index.html.
#include "cli/commands.h"

#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_command.h"
#include "cli/cli_support.h"
#include "cli/progress.h"
#include "reports/files/folder_identity.h"
#include "reports/files/run_info.h"
#include "reports/pages/ablation_report.h"
#include "sweeps/ablation.h"

namespace perch {
namespace {

struct AblateArguments {
  std::string config;
  std::string controller;
  bool factorial = false;
  std::string out;
  StudyOverrides overrides;  // --samples, --seed
  int threads = 0;
  bool no_report = false;
  bool quiet = false;
  bool force = false;
};

// --controller, else the study's ablation.controller; empty after printing why when neither names one.
std::string ChosenController(const AblateArguments& args, const Study& study) {
  if (!args.controller.empty()) return args.controller;
  if (!study.ablation.controller.empty()) return study.ablation.controller;
  std::string known;
  for (const ControllerSpec& c : study.controllers) known += (known.empty() ? "" : ", ") + c.name;
  std::cerr << "perch ablate: no controller to take apart. Expected --controller NAME (one of " << known
            << ") or ablation.controller in " << study.source << "\n";
  return "";
}

RunInfo AblationRunInfo(const AblationPlan& plan, const AblationResult& result) {
  RunInfo info;
  info.command = "perch ablate";
  info.wall_seconds = result.wall_seconds;
  info.threads = result.threads;
  info.samples = result.samples;
  info.samples_run_now = result.samples;
  info.variants = plan.variants.size();
  info.interrupted = result.interrupted;
  info.max_rss_bytes = MaxResidentBytes();
  return info;
}

// ablation.json, run_info.json and (report) index.html; kExitSuccess or the exit code printed why.
int WriteResults(OutputFolder& folder, const AblationPlan& plan, const AblationResult& result,
                 const nlohmann::json& ablation, bool report) {
  if (const int code = WriteOrComplain(folder, "ablation.json", ablation.dump(1) + "\n"); code != kExitSuccess) {
    return code;
  }
  if (const int code = ReportStatus(WriteRunInfo(folder, AblationRunInfo(plan, result))); code != kExitSuccess) {
    return code;
  }
  if (!report) return kExitSuccess;
  std::string html;
  if (Status s = AblationHtml(ablation, plan.study.resolved_yaml, &html); !s.ok()) {
    std::cerr << "perch: " << s.message << "\n";
    return kExitRuntimeFailure;
  }
  return WriteOrComplain(folder, "index.html", html);
}

int RunAblateCommand(const AblateArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  const std::string controller = ChosenController(args, study);
  if (controller.empty()) return kExitBadInput;
  AblationPlan plan;
  if (const int code = ReportStatus(
          MakeAblationPlan(study, controller, args.factorial || study.ablation.factorial, &plan), "perch ablate");
      code != kExitSuccess) {
    return code;
  }
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "ablate_" + controller) : args.out;
  OutputFolder folder;
  std::vector<std::string> writes = {kResolvedStudyFileName, kIdentityFileName, "ablation.json", "run_info.json"};
  if (!args.no_report) writes.push_back("index.html");
  if (const int code = OpenOutputFolderOrComplain(folder, dir, "perch ablate", args.force, CommandInputs(args.config, study), writes);
      code != kExitSuccess) {
    return code;
  }
  if (const int code = ReportStatus(WriteStudyAndIdentity(folder, plan.study)); code != kExitSuccess) {
    return code;
  }
  AblationOptions options;
  Progress progress(args.quiet);
  SetRunControl(&options.control, args.threads, &progress);
  AblationResult result;
  Status status;
  {
    StopOnSignals signals;  // SIGINT and SIGTERM: the ablation ends after its current block
    status = RunAblation(plan, options, &result);
  }
  if (const int code = ReportStatus(status, "perch ablate"); code != kExitSuccess) return code;
  const nlohmann::json ablation = AblationJson(plan, result);
  if (const int code = WriteResults(folder, plan, result, ablation, !args.no_report); code != kExitSuccess) return code;
  if (!args.quiet) std::cout << AblationSummaryText(ablation);
  // index.html is the ablation's own page, written above: no MakeReport.
  return FinishResults(folder, {result.interrupted, "partial ablation", "ablation.json", false, args.quiet,
                                std::string("ablation.json,study.resolved.yaml,identity.json,run_info.json") +
                                    (args.no_report ? "" : ",index.html")});
}

}  // namespace

void AddAblateCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<AblateArguments>();
  CLI::App* ablate = app.add_subcommand(
      "ablate",
      "Which modelling choice drives the verdict: run one controller variant under each modelling choice perch "
      "offers (mixer, pitch_command, lag_compensation, acceleration_feedforward, pitch_accel_feedforward, "
      "initial_rotors), one changed at a time against the variant as configured (or every combination with "
      "--factorial), all on the same samples of the study's monte_carlo design (or its cases). Prints and writes "
      "(ablation.json, index.html) each variant's success rate with its Wilson interval, McNemar's exact p against "
      "the configured variant and the criterion whose failure count changes most. Ctrl-C (SIGINT) or SIGTERM "
      "stops after the current block, writes what is done marked incomplete and exits 130 or 143.");
  ablate->add_option("config", args->config, "Study YAML file (e.g. configs/paper_mc.yaml)")->required();
  ablate->add_option("--controller", args->controller,
                     "The variant to take apart (replaces ablation.controller; one of the study's controllers)");
  ablate->add_flag("--factorial", args->factorial,
                   "Every combination of the choices' values (2^6 = 64 variants for gtc and mod) instead of one at a "
                   "time; adds each choice's main effect");
  AddOverrideOptions(ablate, &args->overrides);
  AddThreadsOption(ablate, &args->threads);
  ablate->add_option("--out", args->out, "Output folder (default perch-out/<study name>/ablate_<controller>)")
      ->check(NonEmptyPath());
  ablate->add_flag("--force", args->force,
                   "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  ablate->add_flag("--no-report", args->no_report, "Do not write index.html");
  ablate->add_flag("--quiet", args->quiet, "No progress and no table");
  SetExample(ablate, "perch ablate configs/paper_mc.yaml --controller Mod --samples 2000 --out perch-out/ablate_mod");
  commands->Add(ablate, [args] { return RunAblateCommand(*args); });
}

}  // namespace perch
