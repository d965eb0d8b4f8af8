// `perch tune STUDY --controller NAME...`: tunes each named variant's numeric options for the
// probability of success (sweeps/tuner.h), checks the result on held-out samples, and writes
// tuned.yaml (the study with the tuned values, runnable as is), tune.json and, unless --no-report,
// the convergence figure and index.html.
#include "cli/commands.h"

#include <cstdio>
#include <iostream>

#include "cli/cli_command.h"
#include "cli/cli_support.h"
#include "cli/progress.h"
#include "engine/study/study.h"
#include "reports/files/folder_identity.h"
#include "reports/pages/report_assets.h"
#include "reports/pages/report_assets.h"
#include "sweeps/tuner.h"

namespace perch {
namespace {

struct TuneArguments {
  std::string config;
  StudyOverrides overrides;  // --set
  std::vector<std::string> controllers;
  std::string out;
  bool no_report = false;
  bool quiet = false;
  bool force = false;
  int threads = 0;
};

// Each --controller as an index of the study; empty after printing why not.
std::vector<std::size_t> TunedControllersOrComplain(const Study& study, const std::vector<std::string>& names) {
  std::vector<std::size_t> indices;
  for (const std::string& name : names) {
    const int index = FindControllerOrComplain(study, name);
    if (index < 0) return {};
    for (const std::size_t earlier : indices) {
      if (earlier == static_cast<std::size_t>(index)) {
        std::cerr << "perch tune: --controller " << name << " is given twice\n";
        return {};
      }
    }
    indices.push_back(static_cast<std::size_t>(index));
  }
  return indices;
}

// Tunes and validates each controller; false on an error (printed). *interrupted when stopped.
bool TuneAll(const Study& study, const std::vector<std::size_t>& indices, const TuneArguments& args,
             std::vector<TuneResult>* results, bool* interrupted) {
  Progress progress(args.quiet);
  TunerOptions options;
  SetRunControl(&options.control, args.threads, &progress);
  StopOnSignals signals;  // SIGINT and SIGTERM: keep the best point so far, complete: false
  for (const std::size_t index : indices) {
    TuneResult result;
    progress.SetUnit("evaluations");
    progress.Start("tune " + study.controllers[index].name, static_cast<std::uint64_t>(study.tune.max_evaluations));
    if (Status s = TuneController(study, index, options, &result); !s.ok()) {
      std::cerr << "perch: invalid study: " << s.message << "\n";
      return false;
    }
    progress.Finish(result.evaluations.size());
    if (result.evaluations.empty()) {
      *interrupted = true;
      return true;
    }
    results->push_back(std::move(result));
    if (!results->back().complete) {
      *interrupted = true;
      return true;
    }
    progress.SetDetail("");
    progress.SetUnit("samples");
    progress.Start("held-out " + study.controllers[index].name,
                   2 * static_cast<std::uint64_t>(study.tune.validation_samples));
    if (Status s = ValidateTuned(study, options, &results->back()); !s.ok()) {
      if (options.control.stopped()) {
        *interrupted = true;
        return true;
      }
      std::cerr << "perch: " << s.message << "\n";
      return false;
    }
    progress.Finish(2 * static_cast<std::uint64_t>(study.tune.validation_samples));
  }
  return true;
}

int WriteTuneOutputs(const Study& study, const std::vector<TuneResult>& results, const TuneArguments& args,
                     OutputFolder& folder) {
  Study tuned;
  if (Status s = MakeTunedStudy(study, results, &tuned); !s.ok()) return ReportStatus(s);  // internal: exit 3
  const std::string header = "# " + study.name + " with the values perch tune found (tune.json) for:";
  std::string names;
  for (const TuneResult& r : results) names += " " + r.controller;
  int code = WriteOrComplain(folder, "tuned.yaml", header + names + ". Run it with: perch mc tuned.yaml\n" +
                                                   tuned.resolved_yaml);
  if (code == kExitSuccess) code = WriteOrComplain(folder, "tune.json", TuneJson(study, results).dump(1) + "\n");
  if (code != kExitSuccess) return code;
  (void)args;
  return kExitSuccess;
}

int RunTuneCommand(const TuneArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  const std::vector<std::size_t> indices = TunedControllersOrComplain(study, args.controllers);
  if (indices.empty()) return kExitBadInput;
  for (const std::size_t index : indices) {  // bad parameters are bad input, before any folder is touched
    std::vector<TunedParameter> parameters;
    if (Status s = ResolveTuneParameters(study, index, &parameters); !s.ok()) {
      std::cerr << "perch: invalid study: " << s.message << "\n";
      return kExitBadInput;
    }
  }
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "tune") : args.out;
  OutputFolder folder;
  std::vector<std::string> writes = {kResolvedStudyFileName, kIdentityFileName, "tuned.yaml", "tune.json"};
  if (!args.no_report) writes.insert(writes.end(), kReportNames.begin(), kReportNames.end());
  if (const int code = OpenOutputFolderOrComplain(folder, dir, "perch tune", args.force, CommandInputs(args.config, study), writes);
      code != kExitSuccess) {
    return code;
  }
  if (const int code = ReportStatus(WriteStudyAndIdentity(folder, study)); code != kExitSuccess) {
    return code;
  }
  std::vector<TuneResult> results;
  bool interrupted = false;
  if (!TuneAll(study, indices, args, &results, &interrupted)) return kExitBadInput;
  if (!results.empty()) {
    if (const int code = WriteTuneOutputs(study, results, args, folder); code != kExitSuccess) return code;
  }
  if (!args.quiet) std::cout << TuneSummaryText(study, results);
  return FinishResults(folder, {interrupted, "the best point so far", "tune.json", !args.no_report, args.quiet,
                                std::string("tuned.yaml,tune.json,study.resolved.yaml,identity.json") +
                                    (args.no_report ? "" : ",index.html,figures/")});
}

}  // namespace

void AddTuneCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<TuneArguments>();
  CLI::App* tune = app.add_subcommand(
      "tune",
      "Tune a controller variant's numeric options (the study's `tune:` section; default: gtc/mod's four feedback "
      "gains, tvlqr's Bryson tolerances, within [0.2x, 5x] of its values on a log scale) to maximise the success "
      "rate over the study's perturbations: a smooth surrogate of it on fixed training samples, NLopt's global "
      "search then a local polish, every candidate on all cores. Then runs the tuned and untuned variant on "
      "held-out samples (Wilson intervals, one-sided McNemar test). Writes tuned.yaml (the study with the tuned "
      "values, runnable as `perch mc tuned.yaml`), tune.json (every evaluation) and the report (index.html).");
  SetExample(tune, "perch tune configs/paper_mc.yaml --controller Mod --out runs/tune_mod");
  tune->add_option("config", args->config, "Study YAML file (e.g. configs/paper_mc.yaml)")->required();
  AddSetOption(tune, &args->overrides);
  tune->add_option("--controller", args->controllers,
                   "Controller entry to tune, by name (repeat for several: each is tuned in turn, all written "
                   "into one tuned.yaml)")
      ->required()
      ->expected(1)  // one name per --controller: `--controller A STUDY` leaves STUDY positional
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  tune->add_option("--out", args->out, "Output folder (default perch-out/<study name>/tune)")->check(NonEmptyPath());
  tune->add_flag("--force", args->force,
                 "Replace perch's files in a non-empty output folder (those its .perch-files lists; nothing else)");
  AddThreadsOption(tune, &args->threads);
  tune->add_flag("--no-report", args->no_report, "Do not draw figures or write index.html");
  tune->add_flag("--quiet", args->quiet, "No progress and no summary");
  commands->Add(tune, [args] { return RunTuneCommand(*args); });
}

}  // namespace perch
