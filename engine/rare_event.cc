#include "engine/rare_event.h"

#include <cmath>

#include <boost/math/distributions/normal.hpp>

#include "engine/batch.h"
#include "engine/run.h"
#include "engine/sensitivity.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

bool IsFailure(const RunResult& r, int criterion) {
  if (criterion < 0) return !r.verdict.success;
  return !r.verdict.contact || !(r.verdict.margins[static_cast<std::size_t>(criterion)] >= 0.0);
}

class FailureSink : public BatchSink {
 public:
  FailureSink(int criterion, const ImportanceDesign* design) : criterion_(criterion), design_(design) {}
  SinkVerdict ConsumeBlock(std::uint64_t first, std::span<const Perturbation>, std::span<const RunResult> results) override {
    for (std::size_t j = 0; j < results.size(); ++j) {
      double w = 1.0;
      if (design_ != nullptr) design_->Draw(first + j, &w);  // pure in the index: the weight of this sample
      weights.push_back(w);
      failures.push_back(IsFailure(results[j], criterion_));
    }
    return SinkVerdict::kContinue;
  }
  std::vector<double> weights;
  std::vector<bool> failures;

 private:
  int criterion_;
  const ImportanceDesign* design_;
};

}  // namespace

bool EstimateRareFailure(const Study& study, std::size_t controller_index, const RareOptions& options,
                         RareResult* result, std::string* error) {
  if (!study.has_monte_carlo_perturbations()) {
    *error = study.source + ": rare-failure estimation needs monte_carlo.perturbations";
    return false;
  }
  int criterion = -1;
  if (options.criterion != "any") {
    for (std::size_t c = 0; c < kCriterionCount; ++c) {
      if (ToString(Criterion(c)) == options.criterion) criterion = static_cast<int>(c);
    }
    if (criterion < 0) {
      *error = "--criterion " + options.criterion + ": not a criterion name (or `any`)";
      return false;
    }
  }
  Study single = study;
  single.controllers = {study.controllers.at(controller_index)};
  result->controller = single.controllers[0].name;

  // Worst-case direction in z space from the sensitivities: dx/dz at z = 0 maps each target's
  // sensitivity into standard-normal units.
  std::size_t random_count = 0;
  for (const PerturbationSpec& s : study.monte_carlo.perturbations) random_count += s.distribution.IsFixed() ? 0 : 1;
  const ImportanceDesign unshifted(study.monte_carlo, {}, 1.0, study.monte_carlo.seed);
  const std::vector<PerturbationSpec>& random = unshifted.random_targets();
  for (const PerturbationSpec& s : random) result->targets.push_back(s.target);
  ContactSensitivity sens;
  if (!ComputeContactSensitivity(single, 0, result->targets, &sens, error)) return false;
  const auto y0 = ContactQuantities(sens.nominal);
  const boost::math::normal_distribution<> standard;
  std::vector<double> dxdz(random.size());
  for (std::size_t d = 0; d < random.size(); ++d) {
    const double eps = 1e-4;
    dxdz[d] = (random[d].distribution.Quantile(boost::math::cdf(standard, eps)) -
               random[d].distribution.Quantile(boost::math::cdf(standard, -eps))) / (2 * eps);
  }
  Simulator simulator(study.simulation.solver);
  std::vector<std::vector<double>> shifts;
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (criterion >= 0 && static_cast<int>(c) != criterion) continue;
    // Worst-case direction: minus the margin's gradient in z space.
    const auto gy = MarginGradient(Criterion(c), y0, study.plan_options.target_z_m);
    std::vector<double> direction(random.size(), 0.0);
    double norm = 0.0;
    for (std::size_t d = 0; d < random.size(); ++d) {
      for (std::size_t i = 0; i < kContactQuantityCount; ++i) direction[d] -= gy[i] * sens.columns[d][i] * dxdz[d];
      norm += direction[d] * direction[d];
    }
    norm = std::sqrt(norm);
    if (norm <= 0.0) continue;
    for (double& v : direction) v /= norm;
    // Design point: the smallest beta along the direction at which a full run fails (scan, then bisect).
    auto fails_at = [&](double beta) {
      std::vector<double> z(random.size());
      for (std::size_t d = 0; d < z.size(); ++d) z[d] = beta * direction[d];
      return IsFailure(RunOne(single, 0, unshifted.AtNormalCoordinates(z), 0, &simulator), criterion);
    };
    double lo = 0.0, hi = -1.0;
    const int scan_steps = static_cast<int>(std::floor(options.max_beta / 0.25 + 1e-9));
    for (int step = 1; step <= scan_steps; ++step) {
      const double beta = 0.25 * step;
      if (fails_at(beta)) { hi = beta; break; }
      lo = beta;
    }
    if (hi < 0.0) continue;
    for (int i = 0; i < 12; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fails_at(mid) ? hi : lo) = mid;
    }
    result->design_points.push_back({ToString(Criterion(c)), direction, hi});
    std::vector<double> shift(random.size());
    for (std::size_t d = 0; d < shift.size(); ++d) shift[d] = hi * direction[d];
    shifts.push_back(shift);
  }
  const ImportanceDesign design(study.monte_carlo, shifts, options.nominal_fraction, study.monte_carlo.seed);

  BatchOptions batch;
  batch.threads = options.threads;
  batch.sample_count = options.samples;
  FailureSink sink(criterion, &design);
  RunBatch(single, [&design](std::uint64_t i) { double w; return design.Draw(i, &w); }, batch, &sink);
  result->importance = EstimateWeighted(sink.weights, sink.failures);

  if (options.check_samples > 0) {
    const PerturbationDesign plain(study.monte_carlo, options.check_samples, study.monte_carlo.seed);
    FailureSink plain_sink(criterion, nullptr);
    batch.sample_count = options.check_samples;
    RunBatch(single, [&plain](std::uint64_t i) { return plain.Draw(i); }, batch, &plain_sink);
    result->has_plain = true;
    result->plain_samples = static_cast<std::int64_t>(plain_sink.failures.size());
    for (bool f : plain_sink.failures) result->plain_failures += f ? 1 : 0;
    const Interval cp = ClopperPearsonInterval(result->plain_failures, result->plain_samples);
    result->plain_lower = cp.lower;
    result->plain_upper = cp.upper;
  }
  return true;
}

}  // namespace perch
