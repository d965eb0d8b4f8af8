// Importance sampling for rare failures: the study's perturbations are mapped to standard-normal
// coordinates z (z_d = Phi^-1(F_d(x_d)), any distribution with an inverse CDF), samples are drawn
// from a defensive mixture proposal q(z) = a0 phi(z) + sum_k a_k phi(z - mu_k) (the nominal density
// plus one shifted component per design point, so several failure modes are covered and no weight
// exceeds 1 / a0), and each carries the likelihood ratio w(z) = phi(z) / q(z); mean(w * 1[fail]) is
// an unbiased estimate of the failure probability under the study's own distributions.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "engine/core/perturbation.h"
#include "engine/sampling/perturbation_design.h"

namespace perch {

class ImportanceDesign {
 public:
  // Each shift has one entry per non-fixed perturbation of `spec`, in spec order (standard-normal
  // units). `nominal_fraction` a0 in [0, 1) is the nominal component's share; the shifted
  // components share the rest equally. No shifts: plain sampling with unit weights.
  ImportanceDesign(const MonteCarloSpec& spec, std::vector<std::vector<double>> shifts, double nominal_fraction,
                   std::uint64_t seed);

  // Sample `index` of the proposal, its likelihood ratio and (when asked) the mixture component it
  // came from: 0 the nominal one, k the k-th shifted one. Pure in (seed, index); thread-safe. The
  // component is chosen by its own uniform coordinate, independent of the others, so the draws of
  // component 0 are independent draws of the study's own distribution (plain Monte Carlo samples).
  Perturbation Draw(std::uint64_t index, double* weight, std::size_t* component = nullptr) const;

  // The perturbation at standard-normal coordinates z (one per non-fixed target), e.g. a design point.
  Perturbation AtNormalCoordinates(std::span<const double> z) const;

  std::size_t dimensions() const { return random_.size(); }
  const std::vector<PerturbationSpec>& random_targets() const { return random_; }

 private:
  std::vector<PerturbationSpec> fixed_, random_;
  std::vector<std::vector<double>> shifts_;
  double nominal_fraction_;
  std::shared_ptr<const UnitSampler> sampler_;
};

// Weighted estimate of a probability from indicator-weighted samples: mean, standard error and a
// normal-approximation 95 % interval (clipped to [0, 1]).
struct WeightedEstimate {
  std::int64_t samples = 0;
  std::int64_t hits = 0;  // samples with the indicator set
  double probability = 0.0;
  double standard_error = 0.0;
  double lower = 0.0, upper = 0.0;
  double effective_sample_size = 0.0;  // (sum w)^2 / sum w^2 over all samples
};
WeightedEstimate EstimateWeighted(const std::vector<double>& weights, const std::vector<bool>& indicator);

}  // namespace perch
