#include "engine/sampling/perturbation_design.h"

#include <array>
#include <stdexcept>

#include "engine/core/format.h"

namespace perch {

std::string DescribeDispersion(const PerturbationSpec& spec) {
  if (spec.scale == DispersionScale::kAdditive) return spec.distribution.ToString();
  return spec.written.ToString() + " relative to the nominal " + FormatDouble(spec.nominal) + " = " +
         spec.distribution.ToString() + " additive";
}

PerturbationDesign::PerturbationDesign(const MonteCarloSpec& spec, std::uint64_t sample_count, std::uint64_t seed)
    : specs_(spec.perturbations) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (!specs_[i].distribution.IsFixed()) random_dims_.push_back(i);
  }
  if (random_dims_.size() > kPerturbationCount) throw std::logic_error("more random targets than targets");
  sampler_ = std::make_shared<const UnitSampler>(spec.sampler, static_cast<int>(random_dims_.size()), seed,
                                                 sample_count);
}

Perturbation PerturbationDesign::Draw(std::uint64_t index) const {
  Perturbation p{};
  std::array<double, kPerturbationCount> unit{};
  sampler_->Draw(index, std::span<double>(unit.data(), random_dims_.size()));
  for (const PerturbationSpec& s : specs_) {
    if (s.distribution.IsFixed()) p[static_cast<std::size_t>(s.target)] = s.distribution.value;
  }
  for (std::size_t d = 0; d < random_dims_.size(); ++d) {
    const PerturbationSpec& s = specs_[random_dims_[d]];
    p[static_cast<std::size_t>(s.target)] = s.distribution.Quantile(unit[d]);
  }
  return p;
}

}  // namespace perch
