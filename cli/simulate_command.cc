// `perch simulate CONFIG`: one case (or the nominal plan) with one controller, as a time series.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "engine/run.h"
#include "reports/forms/controller_state_fields.h"
#include "reports/forms/case_report.h"
#include "reports/files/trace_csv.h"

namespace perch {
namespace {

struct SimulateArguments {
  std::string config;
  StudyOverrides overrides;  // --set
  std::string case_name;
  std::string controller;
  std::string out;
  bool force = false;
};

int RunSimulateCommand(const SimulateArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study, args.overrides)) return kExitBadInput;
  Case chosen{"nominal", {}};
  std::uint64_t case_index = 0;  // selects the sensor noise of a discrete flight computer
  if (!args.case_name.empty()) {
    bool found = false;
    for (std::size_t i = 0; i < study.cases.size(); ++i) {
      if (study.cases[i].name == args.case_name) { chosen = study.cases[i]; case_index = i; found = true; }
    }
    if (!found) {
      std::cerr << "perch: --case " << args.case_name << ": no such case in " << study.source << "\n";
      return kExitBadInput;
    }
  }
  const int controller = FindControllerOrComplain(study, args.controller);
  if (controller < 0) return kExitBadInput;
  const std::string out_file = args.out.empty() ? DefaultOutputDir(study, "simulate") + "/trace_" + chosen.name + "_" +
                                                      study.controllers[controller].name + ".csv"
                                                : args.out;
  const std::vector<std::string> states = StateNames(study.controllers[controller].controller->States());
  if (const int code = CheckTableFileOrComplain(out_file, "--out", CommandInputs(args.config, study), args.force,
                                                TraceCsv({}, states), TraceSchema(states));
      code != kExitSuccess) {
    return code;
  }
  if (const int code = EnsureParentOrComplain(out_file); code != kExitSuccess) return code;
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  const RunResult result =
      RunOne(study, static_cast<std::size_t>(controller), chosen.perturbation, case_index, &simulator, &trace);
  if (const int code = WriteTableOrComplain(out_file, TraceCsv(trace, states), TraceSchema(states)); code != kExitSuccess) return code;
  const Outcome& o = result.outcome;
  std::printf("%s-%s: %s at t = %.4f s, z = %.4f m, U = %.4f m/s, W = %.4f m/s, theta = %.4f rad, q = %.4f rad/s: %s\n",
              chosen.name.c_str(), study.controllers[controller].name.c_str(), ToString(o.kind).c_str(), o.time_s,
              o.state[kZ], o.state[kU], o.state[kW], o.state[kPitch], o.state[kQ], VerdictText(result).c_str());
  std::printf("wrote %s (%zu rows; units in %s)\n", out_file.c_str(), trace.size(), SchemaSidecarPath(out_file).c_str());
  return kExitSuccess;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Run one case with one controller and write its full time series (state, reference, commands) "
                  "as CSV for plotting.");
  SetExample(simulate, "perch simulate configs/paper_cases.yaml --case Case1 --controller Mod --out runs/case1_mod.csv");
  simulate->add_option("config", args->config, "Study YAML file")->required();
  AddSetOption(simulate, &args->overrides);
  simulate->add_option("--case", args->case_name, "Case name from the study's cases (default: the nominal plan)");
  simulate->add_option("--controller", args->controller, "Controller name (default: the study's first)");
  simulate->add_option("--out", args->out, "Output CSV (default perch-out/<study>/simulate/trace_<case>_<controller>.csv)")
      ->check(NonEmptyPath());
  simulate->add_flag("--force", args->force, "Replace an existing --out file that perch did not write (never an input)");
  commands->Add(simulate, [args] { return RunSimulateCommand(*args); });
}

}  // namespace perch
