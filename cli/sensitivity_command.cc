// `perch sensitivity CONFIG`: the contact sensitivities of every controller (or --controller), their
// linearised envelope beside a Monte Carlo one and the worst-case directions, printed and written to
// sensitivity.json.
#include "cli/commands.h"

#include <cstdio>
#include <memory>
#include <vector>

#include "cli/cli_support.h"
#include "engine/sensitivity_analysis.h"
#include "engine/study/study.h"
#include "reports/forms/sensitivity_report.h"

namespace perch {
namespace {

struct SensitivityArguments {
  std::string config;
  StudyOverrides overrides;  // --set
  std::string controller;
  std::string out;
  std::int64_t mc_samples = 2000;
  int threads = 0;
  bool force = false;
};

int RunSensitivity(const SensitivityArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  const std::vector<std::size_t> controllers = ChosenControllersOrComplain(study, args.controller);
  if (controllers.empty()) return kExitBadInput;
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "sensitivity") : args.out;
  OutputFolder folder;
  if (const int code =
          OpenOutputFolderOrComplain(folder, dir, "perch sensitivity", args.force, CommandInputs(args.config, study), {"sensitivity.json"});
      code != kExitSuccess) {
    return code;
  }
  SensitivityAnalysisOptions options;
  options.mc_samples = static_cast<std::uint64_t>(args.mc_samples);
  options.control.threads = args.threads;
  std::vector<SensitivityAnalysis> analyses;
  for (std::size_t k : controllers) {
    SensitivityAnalysis analysis;
    if (Status status = AnalyzeSensitivity(study, k, options, &analysis); !status.ok()) return ReportStatus(status);
    std::fputs(SensitivityText(analysis).c_str(), stdout);
    analyses.push_back(std::move(analysis));
  }
  if (const int code = WriteOrComplain(folder, "sensitivity.json", SensitivityJson(study.name, analyses).dump(2) + "\n");
      code != kExitSuccess) {
    return code;
  }
  std::printf("wrote %s\n", folder.Path("sensitivity.json").c_str());
  return kExitSuccess;
}

}  // namespace

void AddSensitivityCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<SensitivityArguments>();
  CLI::App* command = app.add_subcommand(
      "sensitivity",
      "Contact sensitivities d(U, W, theta, q, z, T_att)/d(u0, w0, z0, pitch0, mass, inertia, motor gain, C_F) at the "
      "nominal point by CVODES forward sensitivity analysis (the moving contact time included), a linearised "
      "envelope beside a Monte Carlo one, and the worst-case direction of error per criterion; writes "
      "sensitivity.json.");
  SetExample(command, "perch sensitivity configs/paper_mc.yaml --controller GTC --out runs/sensitivity_gtc");
  command->add_option("config", args->config, "Study YAML file")->required();
  AddSetOption(command, &args->overrides);
  command->add_option("--controller", args->controller, "Only this controller (default: all)");
  AddIntegerOption(command, "--mc-samples", &args->mc_samples, std::int64_t{0}, std::int64_t{1} << 30,
                   "Monte Carlo samples for the comparison (default 2000, capped at the study's; 0: none)");
  AddThreadsOption(command, &args->threads);
  command->add_option("--out", args->out, "Output folder (default perch-out/<study>/sensitivity)")
      ->check(NonEmptyPath());
  command->add_flag("--force", args->force,
                    "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  commands->Add(command, [args] { return RunSensitivity(*args); });
}

}  // namespace perch
