// perch: the command-line tool. Each subcommand loads a study, runs it and writes its results;
// exit codes follow engine/exit_codes.h.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/embedded_config.h"
#include "engine/exit_codes.h"
#include "engine/run.h"
#include "engine/study.h"
#include "reports/case_report.h"
#include "reports/output_files.h"
#include "reports/trace_csv.h"

namespace perch {
namespace {

constexpr const char* kDefaultOutputRoot = "perch-out";

bool LoadOrReport(const std::string& config, Study* study) {
  std::string error;
  const bool ok = config.empty() ? LoadStudyFromText(kEmbeddedDefaultStudy, kEmbeddedDefaultStudyName, study, &error)
                                 : LoadStudyFromFile(config, study, &error);
  if (!ok) std::cerr << "perch: invalid study: " << error << "\n";
  return ok;
}

bool WriteOrReport(const std::string& path, const std::string& content) {
  std::string error;
  if (WriteFileAtomically(path, content, &error)) return true;
  std::cerr << "perch: " << error << "\n";
  return false;
}

std::string PlanSummary(const Study& study) {
  const Plan& p = study.plan;
  char text[512];
  std::snprintf(text, sizeof(text),
                "plan: beta_max = %.3f rad/s^2, T = %.4f s, T_est = %.4f s; start x0 = %.4f m, z0 = %.4f m, "
                "U0 = %.4f m/s, W0 = %.4f m/s; contact U = %.4f m/s at (x, z) = (%.4f, %.4f) m\n",
                p.max_pitch_accel_radps2(), p.min_flight_time_s(), p.duration_s(), p.start().x_m, p.start().z_m,
                p.start().u_mps, p.start().w_mps, p.contact().u_mps, p.contact().x_m, p.contact().z_m);
  return text;
}

int RunCasesCommand(const std::string& config, std::string out_dir, bool quiet) {
  Study study;
  if (!LoadOrReport(config, &study)) return kExitBadInput;
  if (study.cases.empty()) {
    std::cerr << "perch: invalid study: " << study.source << ": the study has no cases. Expected a `cases:` list\n";
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = std::string(kDefaultOutputRoot) + "/" + study.name;
  std::string error;
  if (!EnsureDirectory(out_dir, &error)) {
    std::cerr << "perch: " << error << "\n";
    return kExitRuntimeFailure;
  }
  const std::vector<CaseResult> results = RunCases(study);
  if (!quiet) std::cout << PlanSummary(study) << CaseTableText(study, results);
  const bool written = WriteOrReport(out_dir + "/study.resolved.yaml", study.resolved_yaml) &&
                       WriteOrReport(out_dir + "/cases.csv", CaseCsv(study, results)) &&
                       WriteOrReport(out_dir + "/cases.json", CaseJson(study, results).dump(2) + "\n");
  if (!written) return kExitRuntimeFailure;
  if (!quiet) std::cout << "wrote " << out_dir << "/{cases.csv,cases.json,study.resolved.yaml}\n";
  return kExitSuccess;
}

int RunSimulateCommand(const std::string& config, const std::string& case_name, const std::string& controller_name,
                       std::string out_file) {
  Study study;
  if (!LoadOrReport(config, &study)) return kExitBadInput;
  Case chosen{"nominal", {}};
  if (!case_name.empty()) {
    bool found = false;
    for (const Case& c : study.cases) {
      if (c.name == case_name) { chosen = c; found = true; }
    }
    if (!found) {
      std::cerr << "perch: --case " << case_name << ": no such case in " << study.source << "\n";
      return kExitBadInput;
    }
  }
  int controller = 0;
  if (!controller_name.empty()) {
    controller = study.FindController(controller_name);
    if (controller < 0) {
      std::cerr << "perch: --controller " << controller_name << ": no such controller in " << study.source << "\n";
      return kExitBadInput;
    }
  }
  if (out_file.empty()) {
    out_file = std::string(kDefaultOutputRoot) + "/" + study.name + "/trace_" + chosen.name + "_" +
               study.controllers[controller].name + ".csv";
  }
  std::string error;
  const std::filesystem::path parent = std::filesystem::path(out_file).parent_path();
  if (!parent.empty() && !EnsureDirectory(parent.string(), &error)) {
    std::cerr << "perch: " << error << "\n";
    return kExitRuntimeFailure;
  }
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  const RunResult result = RunOne(study, static_cast<std::size_t>(controller), chosen.perturbation, &simulator, &trace);
  if (!WriteOrReport(out_file, TraceCsv(trace))) return kExitRuntimeFailure;
  const Outcome& o = result.outcome;
  std::printf("%s-%s: %s at t = %.4f s, z = %.4f m, U = %.4f m/s, W = %.4f m/s, theta = %.4f rad, q = %.4f rad/s: %s\n",
              chosen.name.c_str(), study.controllers[controller].name.c_str(), ToString(o.kind).c_str(), o.time_s,
              o.state[kZ], o.state[kU], o.state[kW], o.state[kPitch], o.state[kQ],
              result.verdict.success ? "pass" : "FAIL");
  std::printf("wrote %s (%zu rows)\n", out_file.c_str(), trace.size());
  return kExitSuccess;
}

int RunValidateCommand(const std::string& config) {
  Study study;
  if (!LoadOrReport(config, &study)) return kExitBadInput;
  std::cout << "# " << study.source << ": valid. Resolved study (every value used):\n"
            << study.resolved_yaml << "# " << PlanSummary(study);
  return kExitSuccess;
}

int Main(int argc, char** argv) {
  CLI::App app{"perch: Monte Carlo robustness analysis of quadrotor perching controllers.\n"
               "With no subcommand, runs the embedded default study (" +
               std::string(kEmbeddedDefaultStudyName) + ") and writes perch-out/<study name>/."};
  app.set_version_flag("--version", std::string("perch ") + PERCH_VERSION +
                                        (PERCH_SUNDIALS_OPTIMISED ? " (SUNDIALS: optimised build)"
                                                                  : " (SUNDIALS: Debian binary, unoptimised)"));
  app.require_subcommand(0, 1);
  app.footer("Exit codes: 0 success, 1 a check failed, 2 bad input or usage, 3 run-time failure (I/O), "
             "130 interrupted.");

  std::string config, out, case_name, controller_name;
  bool quiet = false;

  CLI::App* cases = app.add_subcommand(
      "cases", "Run every explicit case of a study through every controller and print the paper's Table 3 columns "
               "(T_att, z, U, W, theta, q and the verdict per criterion); writes cases.csv, cases.json and the "
               "resolved study to the output folder.");
  cases->add_option("config", config, "Study YAML file (e.g. configs/paper_cases.yaml)")->required();
  cases->add_option("--out", out, "Output folder (default perch-out/<study name>)");
  cases->add_flag("--quiet", quiet, "Print nothing on success");

  CLI::App* simulate = app.add_subcommand(
      "simulate", "Run one case with one controller and write its full time series (state, reference, commands) "
                  "as CSV for plotting.");
  simulate->add_option("config", config, "Study YAML file")->required();
  simulate->add_option("--case", case_name, "Case name from the study's cases (default: the nominal plan)");
  simulate->add_option("--controller", controller_name, "Controller name (default: the study's first)");
  simulate->add_option("--out", out, "Output CSV (default perch-out/<study>/trace_<case>_<controller>.csv)");

  CLI::App* validate = app.add_subcommand(
      "validate", "Check a study file and print the resolved study (every value used, defaults included) "
                  "without running it.");
  validate->add_option("config", config, "Study YAML file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }
  if (*cases) return RunCasesCommand(config, out, quiet);
  if (*simulate) return RunSimulateCommand(config, case_name, controller_name, out);
  if (*validate) return RunValidateCommand(config);
  return RunCasesCommand("", "", false);
}

}  // namespace
}  // namespace perch

int main(int argc, char** argv) {
  try {
    return perch::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "perch: internal error: " << e.what() << "\n";
    return perch::kExitRuntimeFailure;
  }
}
