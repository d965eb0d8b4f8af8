#include "cli/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "engine/batch.h"
#include "cli/cli_support.h"
#include "engine/sensitivity.h"
#include "engine/study_reader.h"
#include "engine/monte_carlo.h"
#include "reports/output_files.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

struct SensitivityArguments {
  std::string config;
  std::string controller;
  std::string out;
  std::int64_t mc_samples = 2000;
  int threads = 0;
};

// Collects the contact quantities of one controller's runs.
class ContactCollector : public BatchSink {
 public:
  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult> results) override {
    for (const RunResult& r : results) {
      if (r.outcome.kind != OutcomeKind::kContact) continue;
      const auto q = ContactQuantities(r.outcome);
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) values[i].push_back(q[i]);
    }
    return SinkVerdict::kContinue;
  }
  std::array<std::vector<double>, kContactQuantityCount> values;
};

int RunSensitivity(const SensitivityArguments& args) {
  Study study;
  std::string error;
  if (!LoadStudyFromFile(args.config, &study, &error)) {
    std::cerr << "perch: invalid study: " << error << "\n";
    return kExitBadInput;
  }
  std::vector<std::size_t> controllers;
  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    if (args.controller.empty() || study.controllers[k].name == args.controller) controllers.push_back(k);
  }
  if (controllers.empty()) {
    std::cerr << "perch: --controller " << args.controller << ": no such controller in " << study.source << "\n";
    return kExitBadInput;
  }
  // Perturbation scales: the study's Monte Carlo standard deviations where given, else 1 unit.
  const std::vector<PerturbationTarget> parameters = DefaultSensitivityParameters();
  std::vector<double> sigma(parameters.size(), 1.0);
  std::vector<bool> perturbed(parameters.size(), false);
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    for (const PerturbationSpec& s : study.monte_carlo.perturbations) {
      if (s.target == parameters[j] && !s.distribution.IsFixed()) {
        sigma[j] = s.distribution.StdDev();
        perturbed[j] = true;
      }
    }
  }
  nlohmann::json doc = {{"study", study.name}, {"controllers", nlohmann::json::array()}};
  for (std::size_t k : controllers) {
    ContactSensitivity sens;
    if (!ComputeContactSensitivity(study, k, parameters, &sens, &error)) {
      std::cerr << "perch: " << study.controllers[k].name << ": " << error << "\n";
      return kExitRuntimeFailure;
    }
    const auto nominal = ContactQuantities(sens.nominal);
    std::printf("%s: nominal contact t = %.4f s, U = %.4f m/s, W = %.4f m/s, theta = %.4f rad, q = %.4f rad/s, "
                "z = %.4f m\n", sens.controller.c_str(), nominal[5], nominal[0], nominal[1], nominal[2], nominal[3],
                nominal[4]);
    std::printf("  %-10s", "d(row)/d");
    for (PerturbationTarget p : parameters) std::printf(" %14s", ToString(p).c_str());
    std::printf("\n");
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
      std::printf("  %-10s", kContactQuantityNames[i]);
      for (std::size_t j = 0; j < parameters.size(); ++j) std::printf(" %14.6g", sens.columns[j][i]);
      std::printf("\n");
    }
    if (sens.rotor_saturation) {
      std::printf("  NOTE: rotor commands sit at a limit during %.1f %% of the nominal run; the right-hand side has "
                  "kinks there and the sensitivities are those of the saturated branch\n",
                  100.0 * sens.saturated_fraction);
    } else {
      std::printf("  rotor commands stay inside their limits: the right-hand side is smooth along the nominal run\n");
    }

    // Linearised envelope: mean = nominal + J mean(p), var = sum_j (J_j sigma_j)^2, normal quantiles.
    std::array<double, kContactQuantityCount> lin_mean = nominal, lin_std{};
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
      double var = 0.0;
      for (std::size_t j = 0; j < parameters.size(); ++j) {
        if (!perturbed[j]) continue;
        for (const PerturbationSpec& s : study.monte_carlo.perturbations) {
          if (s.target == parameters[j]) lin_mean[i] += sens.columns[j][i] * s.distribution.Mean();
        }
        var += std::pow(sens.columns[j][i] * sigma[j], 2);
      }
      lin_std[i] = std::sqrt(var);
    }
    nlohmann::json entry = {{"name", sens.controller},
                            {"rotor_saturation", sens.rotor_saturation},
                            {"saturated_fraction", sens.saturated_fraction}};
    for (std::size_t j = 0; j < parameters.size(); ++j) {
      nlohmann::json col;
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) col[kContactQuantityNames[i]] = sens.columns[j][i];
      entry["jacobian"][ToString(parameters[j])] = col;
    }
    if (study.has_monte_carlo_perturbations() && args.mc_samples > 0) {
      Study single = study;
      single.controllers = {study.controllers[k]};
      const std::uint64_t n = std::min<std::uint64_t>(args.mc_samples, study.monte_carlo.samples);
      std::function<Perturbation(std::uint64_t)> draw;
      std::vector<PerturbationTarget> columns;
      if (!MakeSampleSource(single, n, &draw, &columns, &error)) {
        std::cerr << "perch: " << error << "\n";
        return kExitBadInput;
      }
      ContactCollector collector;
      BatchOptions batch;
      batch.sample_count = n;
      batch.threads = args.threads;
      RunBatch(single, draw, batch, &collector);
      const double probabilities[] = {0.05, 0.95};
      std::printf("  linearised envelope (normal approximation) beside Monte Carlo (%llu samples, contacts only):\n",
                  static_cast<unsigned long long>(n));
      std::printf("  %-10s %10s %10s %10s %10s | %10s %10s %10s %10s\n", "", "lin mean", "lin std", "lin q05",
                  "lin q95", "MC mean", "MC std", "MC q05", "MC q95");
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
        const std::vector<double>& v = collector.values[i];
        double mean = 0.0, var = 0.0;
        for (double x : v) mean += x;
        mean /= std::max<std::size_t>(1, v.size());
        for (double x : v) var += (x - mean) * (x - mean);
        const double sd = std::sqrt(var / std::max<std::size_t>(1, v.size() - 1));
        const Envelope e = SummarizeEnvelope(v, probabilities);
        const double q05 = e.count > 0 ? e.quantiles[0].value : NAN, q95 = e.count > 0 ? e.quantiles[1].value : NAN;
        std::printf("  %-10s %10.4f %10.4f %10.4f %10.4f | %10.4f %10.4f %10.4f %10.4f\n", kContactQuantityNames[i],
                    lin_mean[i], lin_std[i], lin_mean[i] - 1.6448536 * lin_std[i],
                    lin_mean[i] + 1.6448536 * lin_std[i], mean, sd, q05, q95);
        entry["envelope"][kContactQuantityNames[i]] = {{"linear_mean", lin_mean[i]}, {"linear_std", lin_std[i]},
                                                       {"mc_mean", mean}, {"mc_std", sd}, {"mc_q05", q05},
                                                       {"mc_q95", q95}, {"mc_contacts", v.size()}};
      }
    }

    // Worst-case direction per criterion, in units of each perturbed parameter's std.
    const Verdict verdict = Judge(study.success, study.plan_options.target_z_m, sens.nominal);
    std::printf("  worst-case direction of error per criterion (unit vector in std units of the perturbed "
                "parameters; margin after a 1-std step that way, linearised):\n");
    for (std::size_t criterion = 0; criterion < kCriterionCount; ++criterion) {
      const double margin = verdict.margins[criterion];
      const auto weight = MarginGradient(Criterion(criterion), nominal, study.plan_options.target_z_m);
      std::vector<double> g(parameters.size(), 0.0);
      double norm = 0.0;
      for (std::size_t j = 0; j < parameters.size(); ++j) {
        if (!perturbed[j] && study.has_monte_carlo_perturbations()) continue;
        for (std::size_t i = 0; i < kContactQuantityCount; ++i) g[j] += weight[i] * sens.columns[j][i];
        g[j] *= sigma[j];
        norm += g[j] * g[j];
      }
      norm = std::sqrt(norm);
      std::printf("    %-18s margin %+9.4f  after 1 std %+9.4f  direction", ToString(Criterion(criterion)).c_str(), margin,
                  margin - norm);
      nlohmann::json dir = nlohmann::json::object();
      for (std::size_t j = 0; j < parameters.size(); ++j) {
        if (g[j] == 0.0) continue;
        std::printf(" %s %+.3f", ToString(parameters[j]).c_str(), norm > 0 ? -g[j] / norm : 0.0);
        dir[ToString(parameters[j])] = norm > 0 ? -g[j] / norm : 0.0;
      }
      std::printf("\n");
      entry["worst_case"][ToString(Criterion(criterion))] = {
          {"margin", margin}, {"margin_after_1_std", margin - norm}, {"direction", dir}};
    }
    doc["controllers"].push_back(entry);
  }
  const std::string dir = args.out.empty() ? DefaultOutputDir(study, "sensitivity") : args.out;
  if (!EnsureDirectory(dir, &error) || !WriteFileAtomically(dir + "/sensitivity.json", doc.dump(2) + "\n", &error)) {
    std::cerr << "perch: " << error << "\n";
    return kExitRuntimeFailure;
  }
  std::printf("wrote %s/sensitivity.json\n", dir.c_str());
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
  command->add_option("config", args->config, "Study YAML file")->required();
  command->add_option("--controller", args->controller, "Only this controller (default: all)");
  command->add_option("--mc-samples", args->mc_samples,
                      "Monte Carlo samples for the comparison (default 2000, capped at the study's; 0: none)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 30));
  command->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  command->add_option("--out", args->out, "Output folder (default perch-out/<study>/sensitivity)");
  commands->Add(command, [args] { return RunSensitivity(*args); });
}

}  // namespace perch
