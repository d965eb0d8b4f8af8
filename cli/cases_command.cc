// `perch cases CONFIG`: every explicit case through every controller, the paper's Table 3 columns.
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "engine/core/memory_budget.h"
#include "reports/files/folder_identity.h"
#include "reports/files/streamed_file.h"
#include "reports/forms/case_report.h"

namespace perch {
namespace {

struct CasesArguments {
  std::string config;
  std::string out;
  StudyOverrides overrides;  // --set
  bool quiet = false;
  bool force = false;
};

// cases.csv (with its schema) and cases.json, a row at a time: a row's memory, not the table's.
Status WriteCaseFiles(OutputFolder& folder, const Study& study, const std::vector<CaseResult>& results) {
  if (Status s = folder.WriteFile(SchemaSidecarPath("cases.csv"), TableSchemaJson(CasesSchema())); !s.ok()) return s;
  if (Status s = folder.ClaimAll({"cases.csv", "cases.json"}); !s.ok()) return s;
  StreamedFile csv;
  if (Status s = csv.Open(folder.Path("cases.csv")); !s.ok()) return s;
  std::string rows = CsvHeader(CasesSchema()) + '\n';
  for (const CaseResult& r : results) {
    AppendCaseCsvRow(r, &rows);
    if (rows.size() < (std::size_t{1} << 16)) continue;
    if (Status s = csv.Append(rows); !s.ok()) return s;
    rows.clear();
  }
  if (Status s = csv.Append(rows); !s.ok()) return s;
  if (Status s = csv.Commit(); !s.ok()) return s;
  StreamedFile json;
  std::string before, after;
  SplitAtEmptyArray(CaseJsonHead(study), "results", 2, &before, &after);
  if (Status s = json.Open(folder.Path("cases.json")); !s.ok()) return s;
  if (Status s = json.Append(before + (results.empty() ? "[]" : "")); !s.ok()) return s;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (Status s = json.Append(TopLevelArrayElement(CaseJsonRow(results[i]), 2, i, results.size())); !s.ok()) return s;
  }
  if (Status s = json.Append(after + "\n"); !s.ok()) return s;
  return json.Commit();
}

int RunCasesCommand(const CasesArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  if (study.cases.empty()) {
    std::cerr << "perch: invalid study: " << study.source << ": the study has no cases. Expected a `cases:` list\n";
    return kExitBadInput;
  }
  const std::string out_dir = args.out.empty() ? DefaultOutputDir(study, "cases") : args.out;
  OutputFolder folder;
  const std::vector<std::string> writes = {kResolvedStudyFileName, kIdentityFileName, "cases.csv", "cases.schema.json",
                                           "cases.json"};
  if (const int code =
          OpenOutputFolderOrComplain(folder, out_dir, "perch cases", args.force, CommandInputs(args.config, study), writes);
      code != kExitSuccess) {
    return code;
  }
  // What the runs keep (the files are written a row at a time), refused up front when it cannot fit.
  const std::uint64_t runs = study.cases.size() * study.controllers.size();
  if (const int code = ReportStatus(CheckMemoryBudget(
          "perch cases: " + std::to_string(study.cases.size()) + " cases x " +
              std::to_string(study.controllers.size()) + " controllers",
          runs * kCaseResultBytes, 0, std::to_string(kCaseResultBytes) + " bytes per case and controller"));
      code != kExitSuccess) {
    return code;
  }
  const std::vector<CaseResult> results = RunCases(study);
  if (!args.quiet) {
    std::cout << PlanSummary(study) << CaseTableHead(study);
    for (const CaseResult& r : results) std::cout << CaseTableRow(r);
  }
  int code = ReportStatus(WriteStudyAndIdentity(folder, study));
  if (code == kExitSuccess) code = ReportStatus(WriteCaseFiles(folder, study, results));
  if (code != kExitSuccess) return code;
  if (!args.quiet) {
    std::cout << "wrote " << out_dir << "/{cases.csv,cases.schema.json,cases.json,study.resolved.yaml,identity.json}\n";
  }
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
  AddSetOption(cases, &args->overrides);
  cases->add_option("--out", args->out, "Output folder (default perch-out/<study name>/cases)")->check(NonEmptyPath());
  cases->add_flag("--force", args->force,
                  "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  cases->add_flag("--quiet", args->quiet, "Print nothing on success");
  commands->Add(cases, [args] { return RunCasesCommand(*args); });
}

}  // namespace perch
