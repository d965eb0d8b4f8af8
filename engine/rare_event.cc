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
  FailureSink(int criterion, const ImportanceDesign* design, const RareOptions* options = nullptr)
      : criterion_(criterion), design_(design), options_(options) {}
  SinkVerdict ConsumeBlock(std::uint64_t first, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    if (options_ != nullptr && options_->on_block) options_->on_block(first, perturbations, results);
    for (std::size_t j = 0; j < results.size(); ++j) {
      double w = 1.0;
      std::size_t component = 0;
      if (design_ != nullptr) design_->Draw(first + j, &w, &component);  // pure in the index: this sample's weight
      weights.push_back(w);
      failures.push_back(IsFailure(results[j], criterion_));
      if (component == 0) {
        ++nominal_draws;
        nominal_failures += failures.back() ? 1 : 0;
      }
    }
    return SinkVerdict::kContinue;
  }
  std::vector<double> weights;
  std::vector<bool> failures;
  std::int64_t nominal_draws = 0, nominal_failures = 0;

 private:
  int criterion_;
  const ImportanceDesign* design_;
  const RareOptions* options_;
};

// -1 for "any" (not a success), else the criterion's index.
Status ParseCriterion(const std::string& name, int* criterion) {
  *criterion = -1;
  if (name == "any") return Status::Ok();
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (ToString(Criterion(c)) == name) *criterion = static_cast<int>(c);
  }
  if (*criterion < 0) return Status::BadInput("--criterion " + name + ": not a criterion name (or `any`)");
  return Status::Ok();
}

// dx/dz at z = 0 for each random target: maps its sensitivity into standard-normal units.
std::vector<double> NormalScales(const std::vector<PerturbationSpec>& random) {
  const boost::math::normal_distribution<> standard;
  std::vector<double> dxdz(random.size());
  for (std::size_t d = 0; d < random.size(); ++d) {
    const double eps = 1e-4;
    dxdz[d] = (random[d].distribution.Quantile(boost::math::cdf(standard, eps)) -
               random[d].distribution.Quantile(boost::math::cdf(standard, -eps))) / (2 * eps);
  }
  return dxdz;
}

// Worst-case direction of `criterion` in z space: minus the margin's gradient, as a unit vector;
// empty when the gradient vanishes.
std::vector<double> WorstCaseDirection(Criterion criterion, const ContactSensitivity& sens,
                                       const std::vector<double>& dxdz, double target_z_m) {
  const ContactValues gy = MarginGradient(criterion, ContactQuantities(sens.nominal), target_z_m);
  std::vector<double> direction(dxdz.size(), 0.0);
  double norm = 0.0;
  for (std::size_t d = 0; d < dxdz.size(); ++d) {
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) direction[d] -= gy[i] * sens.columns[d][i] * dxdz[d];
    norm += direction[d] * direction[d];
  }
  norm = std::sqrt(norm);
  if (norm <= 0.0) return {};
  for (double& v : direction) v /= norm;
  return direction;
}

// Design point: the smallest beta along `direction` at which a full run fails (scan in steps of
// 0.25 up to max_beta, then bisect); false when none fails within max_beta.
bool FindDesignPoint(const Study& single, const ImportanceDesign& unshifted, const std::vector<double>& direction,
                     int criterion, double max_beta, Simulator* simulator, double* beta) {
  auto fails_at = [&](double b) {
    std::vector<double> z(direction.size());
    for (std::size_t d = 0; d < z.size(); ++d) z[d] = b * direction[d];
    return IsFailure(RunOne(single, 0, unshifted.AtNormalCoordinates(z), 0, simulator), criterion);
  };
  double lo = 0.0, hi = -1.0;
  const int scan_steps = static_cast<int>(std::floor(max_beta / 0.25 + 1e-9));
  for (int step = 1; step <= scan_steps; ++step) {
    const double b = 0.25 * step;
    if (fails_at(b)) { hi = b; break; }
    lo = b;
  }
  if (hi < 0.0) return false;
  for (int i = 0; i < 12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fails_at(mid) ? hi : lo) = mid;
  }
  *beta = hi;
  return true;
}

// Plain Monte Carlo beside the estimate: failures among `samples` draws of the study's own design.
void RunPlainCheck(const Study& single, const Study& study, int criterion, std::uint64_t samples, BatchOptions batch,
                   RareResult* result) {
  const PerturbationDesign plain(study.monte_carlo, samples, study.monte_carlo.seed);
  FailureSink plain_sink(criterion, nullptr);
  batch.sample_count = samples;
  RunBatch(single, [&plain](std::uint64_t i) { return plain.Draw(i); }, batch, &plain_sink);
  result->has_plain = true;
  result->plain_samples = static_cast<std::int64_t>(plain_sink.failures.size());
  for (bool f : plain_sink.failures) result->plain_failures += f ? 1 : 0;
  const Interval cp = ClopperPearsonInterval(result->plain_failures, result->plain_samples);
  result->plain_lower = cp.lower;
  result->plain_upper = cp.upper;
}

}  // namespace

Status EstimateRareFailure(const Study& study, std::size_t controller_index, const RareOptions& options,
                           RareResult* result) {
  // Checked before CVODES is asked for sensitivities to no parameter (CVodeSensInit: NS <= 0).
  std::string fixed;
  bool any_random = false;
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    if (!p.distribution.IsFixed()) any_random = true;
    else fixed += (fixed.empty() ? "" : ", ") + ToString(p.target);
  }
  if (!any_random) {
    return Status::BadInput(
        study.source + ": rare-failure estimation needs a random perturbation in monte_carlo.perturbations (a " +
        "!Uniform, !Gaussian or !TruncatedGaussian): " + study.source +
        (fixed.empty() ? " has none" : " has only fixed ones (" + fixed + "), so nothing is random") +
        ". For fixed errors use perch simulate or perch cases");
  }
  int criterion = -1;
  if (Status parsed = ParseCriterion(options.criterion, &criterion); !parsed.ok()) return parsed;
  Study single = study;
  single.controllers = {study.controllers.at(controller_index)};
  result->controller = single.controllers[0].name;

  const ImportanceDesign unshifted(study.monte_carlo, {}, 1.0, study.monte_carlo.seed);
  const std::vector<PerturbationSpec>& random = unshifted.random_targets();
  for (const PerturbationSpec& s : random) result->targets.push_back(s.target);
  ContactSensitivity sens;
  if (Status computed = ComputeContactSensitivity(single, 0, result->targets, &sens); !computed.ok()) return computed;
  const std::vector<double> dxdz = NormalScales(random);
  Simulator simulator(study.simulation.solver);
  std::vector<std::vector<double>> shifts;
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (criterion >= 0 && static_cast<int>(c) != criterion) continue;
    const std::vector<double> direction = WorstCaseDirection(Criterion(c), sens, dxdz, study.plan_options.target_z_m);
    double beta = 0.0;
    if (direction.empty() ||
        !FindDesignPoint(single, unshifted, direction, criterion, options.max_beta, &simulator, &beta)) {
      continue;
    }
    std::vector<double> shift(random.size());
    for (std::size_t d = 0; d < shift.size(); ++d) shift[d] = beta * direction[d];
    result->design_points.push_back({ToString(Criterion(c)), direction, beta, shift});
    shifts.push_back(shift);
  }
  result->nominal_fraction = shifts.empty() ? 1.0 : options.nominal_fraction;
  const ImportanceDesign design(study.monte_carlo, shifts, options.nominal_fraction, study.monte_carlo.seed);

  BatchOptions batch;
  batch.threads = options.threads;
  batch.sample_count = options.samples;
  FailureSink sink(criterion, &design, &options);
  RunBatch(single, [&design](std::uint64_t i) { double w; return design.Draw(i, &w); }, batch, &sink);
  result->importance = EstimateWeighted(sink.weights, sink.failures);
  result->nominal_draws = sink.nominal_draws;
  result->nominal_failures = sink.nominal_failures;
  if (result->importance.hits == 0) {
    // No failing draw: the weighted estimate and its standard error are 0, and a normal interval
    // would claim certainty. The nominal component's draws are plain Monte Carlo samples of the
    // study's distribution with no failure among them: their exact binomial bound holds.
    result->zero_failure_bound = true;
    result->importance.upper =
        result->nominal_draws > 0 ? ClopperPearsonInterval(0, result->nominal_draws).upper : 1.0;
  }
  if (options.check_samples > 0) RunPlainCheck(single, study, criterion, options.check_samples, batch, result);
  return Status::Ok();
}

}  // namespace perch
