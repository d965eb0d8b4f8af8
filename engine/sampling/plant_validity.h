// What a study's dispersions can do to the plant it simulates: for each dispersed vehicle or wind
// target, the values that leave no physical plant (the sample is recorded as invalid_sample and not
// simulated) or a physical one that cannot hover (flown, and a failure: cannot_hover), with the other
// targets at their nominal values, and the probability the target's distribution puts on them. The
// loader refuses a dispersion whose whole support is non-physical or cannot hover (every sample would
// be invalid or a failure by construction: a typo, such as a sign); `perch validate` warns about the
// others.
#pragma once

#include <string>
#include <vector>

#include "engine/core/perturbation.h"
#include "engine/core/status.h"
#include "engine/core/vehicle.h"
#include "engine/sampling/distribution.h"
#include "engine/sampling/perturbation_design.h"

namespace perch {

enum class PlantEffect {
  kNotPhysical,  // VehicleParams::IsPhysical or Wind::IsValid fails: invalid_sample
  kCannotHover,  // VehicleParams::CanHover fails: cannot_hover
};

// The values d of one target's dispersion between lo and hi (either may be infinite) that break one
// constraint of the plant, the other targets nominal.
struct DispersionRegion {
  PlantEffect effect = PlantEffect::kNotPhysical;
  double lo = 0.0, hi = 0.0;
  bool lo_inclusive = true, hi_inclusive = true;
  std::string constraint;  // as the plant's check words it ("mass_kg > 0")
};

// The regions of `target` for the nominal vehicle (none for the initial-state targets and the
// winds, whose every value is physical).
std::vector<DispersionRegion> PlantRegions(const VehicleParams& nominal, PerturbationTarget target);

// P(d in region) under `d`.
double RegionProbability(const Distribution& d, const DispersionRegion& region);

// "d <= -0.235", "-0.235 < d <= -0.1", "d >= 0.188".
std::string DescribeRegion(const DispersionRegion& region);

// The load-time check: kBadInput when every value of `distribution` (a dispersion of
// `target`, written at `path`, or a sweep axis as a uniform over its range) leaves no physical plant
// that can hover, the values covered by one region or by several together.
Status CheckDispersionIsPhysicalSomewhere(const VehicleParams& nominal, PerturbationTarget target,
                                          const Distribution& distribution, const std::string& path);

// Refused too: a dispersion that makes a sample invalid (no physical plant, the other targets nominal)
// with probability >= kMaxInvalidProbability. Most of its samples would be left out of every rate, so
// the rates rest on a minority of the samples asked for (at 1 - 1e-9: on none, "0/0 valid").
constexpr double kMaxInvalidProbability = 0.5;
Status CheckDispersionIsMostlyPhysical(const VehicleParams& nominal, PerturbationTarget target,
                                       const Distribution& distribution, const std::string& path);

// The load-time check of one fixed perturbation (a case): kBadInput ("plant.mass_kg = -0.065.
// Violated constraint: mass_kg > 0") when its plant or its wind is not physical, or its plant cannot hover.
Status CheckPerturbationIsPhysical(const VehicleParams& nominal, const Perturbation& perturbation);

// A region below this probability is not warned about: even 2^40 samples (the most a study may ask
// for) would expect fewer than 1e-12 x 2^40 = 1.1 of them in it, and 1e-12 is also the least mass a
// truncated normal may keep (kMinTruncatedMass). Issue 26 saw three warnings about a 2.75e-89 chance.
inline constexpr double kNegligibleProbability = 1e-12;

// `perch validate`'s warnings, one line each: every region a dispersion of `perturbations` reaches
// with probability >= kNegligibleProbability, with its probability, and the probability that a sample is invalid (the targets drawn
// independently, as every sampler's dimensions are). Empty when no dispersion can reach one.
std::vector<std::string> DispersionWarnings(const VehicleParams& nominal,
                                            const std::vector<PerturbationSpec>& perturbations);

}  // namespace perch
