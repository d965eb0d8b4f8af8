// `perch replay CONFIG --sample N`: one sample of a Monte Carlo study rerun exactly, as time series.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "engine/core/format.h"
#include "engine/monte_carlo.h"
#include "engine/run.h"
#include "reports/trace_csv.h"

namespace perch {
namespace {

struct ReplayArguments {
  std::string config;
  std::int64_t sample = -1;
  std::string controller;
  std::string out;
};

// The CSV of controller k: --out itself for one controller, else BASE_<sample>_<controller>.csv.
std::string ReplayFile(const Study& study, const ReplayArguments& args, std::size_t k, std::size_t controllers) {
  if (!args.out.empty() && controllers == 1) return args.out;
  const std::string base = args.out.empty() ? DefaultOutputDir(study) + "/replay"
                                            : std::filesystem::path(args.out).replace_extension().string();
  return base + "_" + std::to_string(args.sample) + "_" + study.controllers[k].name + ".csv";
}

void PrintOutcome(const std::string& name, const RunResult& result, const std::string& file) {
  const Outcome& o = result.outcome;
  std::printf("%s: %s at t = %s s, z = %s m, U = %s m/s, W = %s m/s, theta = %s rad, q = %s rad/s, %lld steps: %s\n"
              "  wrote %s\n",
              name.c_str(), ToString(o.kind).c_str(), FormatDouble(o.time_s).c_str(), FormatDouble(o.state[kZ]).c_str(),
              FormatDouble(o.state[kU]).c_str(), FormatDouble(o.state[kW]).c_str(),
              FormatDouble(o.state[kPitch]).c_str(), FormatDouble(o.state[kQ]).c_str(),
              static_cast<long long>(o.steps), result.verdict.success ? "pass" : "FAIL", file.c_str());
}

int RunReplayCommand(const ReplayArguments& args) {
  Study study;
  if (!LoadStudyOrComplain(args.config, &study)) return kExitBadInput;
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  const std::uint64_t count = study.has_monte_carlo_perturbations()
                                  ? static_cast<std::uint64_t>(study.monte_carlo.samples)
                                  : study.cases.size();
  if (!MakeSampleSource(study, count, &draw, &columns, &error)) {
    std::cerr << "perch: invalid study: " << error << "\n";
    return kExitBadInput;
  }
  if (args.sample < 0 || static_cast<std::uint64_t>(args.sample) >= count) {
    std::cerr << "perch: --sample " << args.sample << ": out of range. Violated constraint: 0 <= sample < " << count
              << "\n";
    return kExitBadInput;
  }
  const std::vector<std::size_t> controllers = ChosenControllersOrComplain(study, args.controller);
  if (controllers.empty()) return kExitBadInput;
  const auto sample = static_cast<std::uint64_t>(args.sample);
  const Perturbation perturbation = draw(sample);
  std::printf("sample %lld:", static_cast<long long>(args.sample));
  for (PerturbationTarget t : columns) {
    std::printf(" %s = %s", ToString(t).c_str(), FormatDouble(perturbation[static_cast<std::size_t>(t)]).c_str());
  }
  std::printf("\n");
  Simulator simulator(study.simulation.solver);
  for (std::size_t k : controllers) {
    std::vector<TraceRow> trace;
    const RunResult result = RunOne(study, k, perturbation, sample, &simulator, &trace);
    const std::string file = ReplayFile(study, args, k, controllers.size());
    if (!EnsureParentOrComplain(file) || !WriteOrComplain(file, TraceCsv(trace))) return kExitRuntimeFailure;
    PrintOutcome(study.controllers[k].name, result, file);
  }
  return kExitSuccess;
}

}  // namespace

void AddReplayCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto args = std::make_shared<ReplayArguments>();
  CLI::App* replay = app.add_subcommand(
      "replay", "Rerun one sample of a Monte Carlo study exactly (same bits as its record) and write its time "
                "series per controller.");
  replay->add_option("config", args->config, "Study YAML file")->required();
  replay->add_option("--sample", args->sample, "Sample index, as in records.csv and summary.json")->required();
  replay->add_option("--controller", args->controller, "Only this controller (default: all)");
  replay->add_option("--out", args->out, "Output CSV (default perch-out/<study>/replay_<sample>_<controller>.csv)");
  commands->Add(replay, [args] { return RunReplayCommand(*args); });
}

}  // namespace perch
