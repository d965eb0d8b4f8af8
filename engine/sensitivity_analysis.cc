#include "engine/sensitivity_analysis.h"

#include <algorithm>
#include <cmath>
#include <span>

#include <boost/math/distributions/normal.hpp>

#include "engine/batch.h"
#include "engine/core/statistics.h"
#include "engine/monte_carlo.h"

namespace perch {
namespace {

// Perturbation scales: the study's Monte Carlo standard deviation of each parameter where it is
// perturbed, else 1 unit.
struct ParameterScales {
  std::vector<double> sigma;
  std::vector<bool> perturbed;
};

ParameterScales ScalesOf(const Study& study, const std::vector<PerturbationTarget>& parameters) {
  ParameterScales scales{std::vector<double>(parameters.size(), 1.0), std::vector<bool>(parameters.size(), false)};
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    for (const PerturbationSpec& s : study.monte_carlo.perturbations) {
      if (s.target == parameters[j] && !s.distribution.IsFixed()) {
        scales.sigma[j] = s.distribution.StdDev();
        scales.perturbed[j] = true;
      }
    }
  }
  return scales;
}

// Collects the contact quantities of one controller's runs.
class ContactCollector : public BatchSink {
 public:
  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult> results) override {
    for (const RunResult& r : results) {
      if (r.outcome.kind != OutcomeKind::kContact) continue;
      const ContactValues q = ContactQuantities(r.outcome);
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) values[i].push_back(q[i]);
    }
    return SinkVerdict::kContinue;
  }
  std::array<std::vector<double>, kContactQuantityCount> values;
};

// The linearised envelope: mean = nominal + J mean(p), var = sum_j (J_j sigma_j)^2, normal quantiles.
void LinearEnvelope(const Study& study, const ParameterScales& scales, SensitivityAnalysis* a) {
  const ContactSensitivity& sens = a->sensitivity;
  const double z95 = boost::math::quantile(boost::math::normal_distribution<>(), 0.95);
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    double mean = a->nominal[i], var = 0.0;
    for (std::size_t j = 0; j < sens.parameters.size(); ++j) {
      if (!scales.perturbed[j]) continue;
      for (const PerturbationSpec& s : study.monte_carlo.perturbations) {
        if (s.target == sens.parameters[j]) mean += sens.columns[j][i] * s.distribution.Mean();
      }
      var += std::pow(sens.columns[j][i] * scales.sigma[j], 2);
    }
    QuantityEnvelope& e = a->envelope[i];
    e.linear_mean = mean;
    e.linear_std = std::sqrt(var);
    e.linear_q05 = mean - z95 * e.linear_std;
    e.linear_q95 = mean + z95 * e.linear_std;
  }
}

// The Monte Carlo envelope of the controller alone over the study's first mc_samples samples.
Status MonteCarloEnvelope(const Study& study, std::size_t controller_index, const SensitivityAnalysisOptions& options,
                          SensitivityAnalysis* a) {
  Study single = study;
  single.controllers = {study.controllers[controller_index]};
  const std::uint64_t n = std::min<std::uint64_t>(options.mc_samples, study.monte_carlo.samples);
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  if (Status s = MakeSampleSource(single, n, &draw, &columns); !s.ok()) return s;
  ContactCollector collector;
  BatchOptions batch;
  batch.sample_count = n;
  batch.control.threads = options.control.threads;
  RunBatch(single, draw, batch, &collector);
  const double probabilities[] = {0.05, 0.95};
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    const std::vector<double>& v = collector.values[i];
    double mean = 0.0, var = 0.0;
    for (double x : v) mean += x;
    mean /= std::max<std::size_t>(1, v.size());
    for (double x : v) var += (x - mean) * (x - mean);
    const Envelope envelope = SummarizeEnvelope(v, probabilities);
    QuantityEnvelope& e = a->envelope[i];
    e.mc_mean = mean;
    e.mc_std = std::sqrt(var / std::max<std::size_t>(1, v.size() - 1));
    e.mc_q05 = envelope.count > 0 ? envelope.quantiles[0].value : NAN;
    e.mc_q95 = envelope.count > 0 ? envelope.quantiles[1].value : NAN;
    e.mc_contacts = v.size();
  }
  a->has_monte_carlo = true;
  a->mc_samples = n;
  return Status::Ok();
}

// Worst-case direction per criterion, in units of each perturbed parameter's std (every parameter's
// when the study perturbs none).
std::vector<WorstCaseDirection> WorstCases(const Study& study, const ParameterScales& scales,
                                           const SensitivityAnalysis& a) {
  const ContactSensitivity& sens = a.sensitivity;
  const std::size_t count = sens.parameters.size();
  const Verdict verdict = Judge(study.success, study.plan_options.target_z_m, sens.nominal);
  std::vector<WorstCaseDirection> cases;
  for (std::size_t criterion = 0; criterion < kCriterionCount; ++criterion) {
    const ContactValues weight = MarginGradient(Criterion(criterion), a.nominal, study.plan_options.target_z_m);
    std::vector<double> g(count, 0.0);
    double norm = 0.0;
    for (std::size_t j = 0; j < count; ++j) {
      if (!scales.perturbed[j] && study.has_monte_carlo_perturbations()) continue;
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) g[j] += weight[i] * sens.columns[j][i];
      g[j] *= scales.sigma[j];
      norm += g[j] * g[j];
    }
    norm = std::sqrt(norm);
    WorstCaseDirection w;
    w.criterion = Criterion(criterion);
    w.margin = verdict.margins[criterion];
    w.margin_after_1_std = w.margin - norm;
    for (std::size_t j = 0; j < count; ++j) {
      if (g[j] != 0.0) w.direction.emplace_back(sens.parameters[j], norm > 0 ? -g[j] / norm : 0.0);
    }
    cases.push_back(std::move(w));
  }
  return cases;
}

}  // namespace

Status AnalyzeSensitivity(const Study& study, std::size_t controller_index, const SensitivityAnalysisOptions& options,
                          SensitivityAnalysis* analysis) {
  SensitivityAnalysis a;
  const std::vector<PerturbationTarget> parameters = DefaultSensitivityParameters();
  if (Status computed = ComputeContactSensitivity(study, controller_index, parameters, &a.sensitivity);
      !computed.ok()) {
    return Status::Failure(study.controllers[controller_index].name + ": " + computed.message);
  }
  a.nominal = ContactQuantities(a.sensitivity.nominal);
  const ParameterScales scales = ScalesOf(study, parameters);
  LinearEnvelope(study, scales, &a);
  if (study.has_monte_carlo_perturbations() && options.mc_samples > 0) {
    if (Status status = MonteCarloEnvelope(study, controller_index, options, &a); !status.ok()) return status;
  }
  a.worst_cases = WorstCases(study, scales, a);
  *analysis = std::move(a);
  return Status::Ok();
}

}  // namespace perch
