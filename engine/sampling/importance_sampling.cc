#include "engine/sampling/importance_sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>

namespace perch {
namespace {

using NormalNoPromotion = boost::math::normal_distribution<
    double, boost::math::policies::policy<boost::math::policies::promote_double<false>>>;

}  // namespace

ImportanceDesign::ImportanceDesign(const MonteCarloSpec& spec, std::vector<std::vector<double>> shifts,
                                   double nominal_fraction, std::uint64_t seed)
    : shifts_(std::move(shifts)), nominal_fraction_(shifts_.empty() ? 1.0 : nominal_fraction) {
  for (const PerturbationSpec& s : spec.perturbations) (s.distribution.IsFixed() ? fixed_ : random_).push_back(s);
  for (const std::vector<double>& shift : shifts_) {
    if (shift.size() != random_.size()) {
      throw std::invalid_argument("ImportanceDesign: a shift has " + std::to_string(shift.size()) +
                                  " entries. Violated constraint: one per non-fixed perturbation (" +
                                  std::to_string(random_.size()) + ")");
    }
  }
  if (!(nominal_fraction_ >= 0.0 && nominal_fraction_ <= 1.0) || (!shifts_.empty() && nominal_fraction_ >= 1.0)) {
    throw std::invalid_argument("ImportanceDesign: nominal_fraction. Violated constraint: 0 <= nominal_fraction < 1");
  }
  // One extra unit dimension chooses the mixture component.
  sampler_ = std::make_shared<const UnitSampler>(SamplerKind::kPseudoRandom, static_cast<int>(random_.size()) + 1,
                                                 seed, 1);
}

Perturbation ImportanceDesign::AtNormalCoordinates(std::span<const double> z) const {
  const NormalNoPromotion standard(0.0, 1.0);
  Perturbation p{};
  for (const PerturbationSpec& s : fixed_) p[static_cast<std::size_t>(s.target)] = s.distribution.value;
  for (std::size_t d = 0; d < random_.size(); ++d) {
    // Phi(z) in (0, 1); far tails are clamped just inside so Quantile stays defined.
    const double u = std::clamp(boost::math::cdf(standard, z[d]), 1e-300, 1.0 - 1e-16);
    p[static_cast<std::size_t>(random_[d].target)] = random_[d].distribution.Quantile(u);
  }
  return p;
}

Perturbation ImportanceDesign::Draw(std::uint64_t index, double* weight, std::size_t* component) const {
  const NormalNoPromotion standard(0.0, 1.0);
  std::array<double, kPerturbationCount + 1> unit{};
  const std::size_t n = random_.size();
  sampler_->Draw(index, std::span<double>(unit.data(), n + 1));
  const std::size_t components = shifts_.size();
  // Component: the nominal one for u < a0, else shifted component k.
  const double pick = unit[n];
  const std::vector<double>* shift = nullptr;
  if (component != nullptr) *component = 0;
  if (pick >= nominal_fraction_) {
    const auto k = std::min(
        static_cast<std::size_t>((pick - nominal_fraction_) / (1.0 - nominal_fraction_) * components), components - 1);
    shift = &shifts_[k];
    if (component != nullptr) *component = k + 1;
  }
  std::array<double, kPerturbationCount> z{};
  for (std::size_t d = 0; d < n; ++d) z[d] = boost::math::quantile(standard, unit[d]) + (shift ? (*shift)[d] : 0.0);
  // w = phi(z) / q(z) = 1 / (a0 + sum_k a_k exp(mu_k . z - |mu_k|^2 / 2)).
  double denominator = nominal_fraction_;
  for (const std::vector<double>& mu : shifts_) {
    double log_ratio = 0.0;
    for (std::size_t d = 0; d < n; ++d) log_ratio += mu[d] * z[d] - 0.5 * mu[d] * mu[d];
    denominator += (1.0 - nominal_fraction_) / components * std::exp(log_ratio);
  }
  *weight = 1.0 / denominator;
  return AtNormalCoordinates(std::span<const double>(z.data(), random_.size()));
}

WeightedEstimate EstimateWeighted(const std::vector<double>& weights, const std::vector<bool>& indicator) {
  WeightedEstimate e;
  e.samples = static_cast<std::int64_t>(weights.size());
  if (weights.empty()) return e;
  double sum = 0.0, sum_sq = 0.0, w_sum = 0.0, w_sq = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double v = indicator[i] ? weights[i] : 0.0;
    e.hits += indicator[i] ? 1 : 0;
    sum += v;
    sum_sq += v * v;
    w_sum += weights[i];
    w_sq += weights[i] * weights[i];
  }
  const double n = static_cast<double>(weights.size());
  e.probability = sum / n;
  const double variance = n > 1 ? std::max(0.0, (sum_sq - n * e.probability * e.probability) / (n - 1)) : 0.0;
  e.standard_error = std::sqrt(variance / n);
  e.lower = std::max(0.0, e.probability - 1.959963984540054 * e.standard_error);
  e.upper = std::min(1.0, e.probability + 1.959963984540054 * e.standard_error);
  e.effective_sample_size = w_sq > 0 ? w_sum * w_sum / w_sq : 0.0;
  return e;
}

}  // namespace perch
