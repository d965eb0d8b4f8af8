// `perch cases CONFIG`: every explicit case through every controller, the paper's Table 3 columns.
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "reports/forms/case_report.h"

namespace perch {
namespace {

struct CasesArguments {
  std::string config;
  std::string out;
  bool quiet = false;
  bool force = false;
};

int RunCasesCommand(const CasesArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study)) return kExitBadInput;
  if (study.cases.empty()) {
    std::cerr << "perch: invalid study: " << study.source << ": the study has no cases. Expected a `cases:` list\n";
    return kExitBadInput;
  }
  const std::string out_dir = args.out.empty() ? DefaultOutputDir(study, "cases") : args.out;
  OutputFolder folder;
  if (const int code = OpenOutputFolderOrComplain(folder, out_dir, "perch cases", args.force, CommandInputs(args.config, study),
                                                  {"study.resolved.yaml", "cases.csv", "cases.schema.json", "cases.json"});
      code != kExitSuccess) {
    return code;
  }
  const std::vector<CaseResult> results = RunCases(study);
  if (!args.quiet) std::cout << PlanSummary(study) << CaseTableText(study, results);
  int code = WriteOrComplain(folder, "study.resolved.yaml", study.resolved_yaml);
  if (code == kExitSuccess) code = WriteTableOrComplain(folder, "cases.csv", CaseCsv(study, results), CasesSchema());
  if (code == kExitSuccess) code = WriteOrComplain(folder, "cases.json", CaseJson(study, results).dump(2) + "\n");
  if (code != kExitSuccess) return code;
  if (!args.quiet) std::cout << "wrote " << out_dir << "/{cases.csv,cases.schema.json,cases.json,study.resolved.yaml}\n";
  return kExitSuccess;
}

}  // namespace

void AddCasesCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<CasesArguments>();
  CLI::App* cases = app.add_subcommand(
      "cases", "Run every explicit case of a study through every controller and print the paper's Table 3 columns "
               "(T_att, z, U, W, theta, q and the verdict per criterion); writes cases.csv, cases.json and the "
               "resolved study to the output folder.");
  SetExample(cases, "perch cases configs/paper_cases.yaml --out runs/paper_cases");
  cases->add_option("config", args->config, "Study YAML file (e.g. configs/paper_cases.yaml)")->required();
  cases->add_option("--out", args->out, "Output folder (default perch-out/<study name>/cases)")->check(NonEmptyPath());
  cases->add_flag("--force", args->force,
                  "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  cases->add_flag("--quiet", args->quiet, "Print nothing on success");
  commands->Add(cases, [args] { return RunCasesCommand(*args); });
}

}  // namespace perch
