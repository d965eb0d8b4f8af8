// The Monte Carlo design of a study: which perturbation targets are drawn from which
// distribution, by which sampler and seed; and the map from a sample index to its perturbation,
// a pure function of (design, index) so any sample can be replayed and thread count never matters.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/perturbation.h"
#include "engine/sampling/distribution.h"
#include "engine/sampling/sampler.h"

namespace perch {

struct PerturbationSpec {
  PerturbationSpec() = default;
  // An additive dispersion ({target, distribution}, as most code builds one): `written` is the same.
  PerturbationSpec(PerturbationTarget t, const Distribution& d) : target(t), distribution(d), written(d) {}

  PerturbationTarget target = PerturbationTarget::kU0;
  Distribution distribution;  // of the delta added to the nominal value, in the target's unit
  // As the study wrote it: with kRelative, `written` holds fractions of the nominal value and
  // `distribution` is `written` times the nominal (the loader resolves it once); else the two are equal.
  DispersionScale scale = DispersionScale::kAdditive;
  Distribution written;
  double nominal = 0.0;  // kRelative: the nominal value `written` was scaled by
};

// "Normal{mean: 0, stddev: 0.025}" for an additive dispersion; for a relative one, what it was written
// as and what it resolves to: "Normal{mean: 0, stddev: 0.05} relative to the nominal 0.5 =
// Normal{mean: 0, stddev: 0.025} additive".
std::string DescribeDispersion(const PerturbationSpec& spec);

struct MonteCarloSpec {
  std::int64_t samples = 1000;
  std::uint64_t seed = 1;
  SamplerKind sampler = SamplerKind::kPseudoRandom;
  std::vector<PerturbationSpec> perturbations;  // in PerturbationTarget order, each at most once
};

class PerturbationDesign {
 public:
  // `sample_count` is the batch size (it matters for Latin hypercube only).
  PerturbationDesign(const MonteCarloSpec& spec, std::uint64_t sample_count, std::uint64_t seed);

  // The perturbation of sample `index`: each non-fixed target gets Quantile(u_d) with u the
  // sampler's point `index`; fixed targets get their value. Allocation-free, thread-safe.
  Perturbation Draw(std::uint64_t index) const;

  const std::vector<PerturbationSpec>& specs() const { return specs_; }

 private:
  std::vector<PerturbationSpec> specs_;
  std::vector<std::size_t> random_dims_;  // indices into specs_ of the non-fixed targets
  std::shared_ptr<const UnitSampler> sampler_;
};

}  // namespace perch
