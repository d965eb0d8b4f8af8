#include "engine/sampling/plant_validity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/core/format.h"

namespace perch {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The constraints as VehicleParams::IsPhysical / CanHover and Wind::IsValid word them.
constexpr const char* kHoverMax = "max_thrust_ratio > 1 (the rotors must be able to hover)";
constexpr const char* kHoverMin = "min_thrust_ratio < 1 (the rotors must be able to hover)";
constexpr const char* kOrdered = "min_thrust_ratio < max_thrust_ratio";

DispersionRegion Below(PlantEffect effect, double hi, bool inclusive, std::string constraint) {
  return {effect, -kInf, hi, false, inclusive, std::move(constraint)};
}
DispersionRegion Above(PlantEffect effect, double lo, bool inclusive, std::string constraint) {
  return {effect, lo, kInf, inclusive, false, std::move(constraint)};
}
DispersionRegion Between(PlantEffect effect, double lo, bool lo_inclusive, double hi, bool hi_inclusive,
                         std::string constraint) {
  return {effect, lo, hi, lo_inclusive, hi_inclusive, std::move(constraint)};
}

// A positive parameter p + d: non-physical for d <= -p.
DispersionRegion NonPositive(double nominal, const std::string& name) {
  return Below(PlantEffect::kNotPhysical, -nominal, true, name + " > 0");
}

std::string Probability(double p) {
  char text[32];
  std::snprintf(text, sizeof(text), p != 0.0 && p < 1e-4 ? "%.3g" : "%.4f", p);
  return text;
}

}  // namespace

std::vector<DispersionRegion> PlantRegions(const VehicleParams& n, PerturbationTarget target) {
  constexpr PlantEffect kNone = PlantEffect::kNotPhysical;
  constexpr PlantEffect kHover = PlantEffect::kCannotHover;
  const double r_max = n.max_thrust_ratio, r_min = n.min_thrust_ratio;
  std::vector<DispersionRegion> regions;
  switch (target) {
    case PerturbationTarget::kMass:
      // The motors' speed limits stay (engine/core/perturbation.h): the plant's thrust ratios scale
      // with m / (m + d).
      regions.push_back(NonPositive(n.mass_kg, "mass_kg"));
      if (r_min > 0.0) regions.push_back(Between(kHover, -n.mass_kg, false, n.mass_kg * (r_min - 1.0), true, kHoverMin));
      regions.push_back(Above(kHover, n.mass_kg * (r_max - 1.0), true, kHoverMax));
      break;
    case PerturbationTarget::kInertia: regions.push_back(NonPositive(n.inertia_kgm2, "inertia_kgm2")); break;
    case PerturbationTarget::kMotorGain: regions.push_back(NonPositive(n.motor_gain_per_s, "motor_gain_per_s")); break;
    case PerturbationTarget::kThrustCoefficient: {
      // The thrust ratios scale with (C + d) / C.
      const double c = n.thrust_coefficient_Ns2;
      regions.push_back(NonPositive(c, "thrust_coefficient_Ns2"));
      regions.push_back(Between(kHover, -c, false, c * (1.0 / r_max - 1.0), true, kHoverMax));
      if (r_min > 0.0) regions.push_back(Above(kHover, c * (1.0 / r_min - 1.0), true, kHoverMin));
      break;
    }
    case PerturbationTarget::kMaxThrustRatio:
      regions.push_back(NonPositive(r_max, "max_thrust_ratio"));
      if (r_min > 0.0) regions.push_back(Between(kNone, -r_max, false, r_min - r_max, true, kOrdered));
      regions.push_back(Between(kHover, r_min - r_max, false, 1.0 - r_max, true, kHoverMax));
      break;
    case PerturbationTarget::kMinThrustRatio:
      regions.push_back(Below(kNone, -r_min, false, "min_thrust_ratio >= 0"));
      regions.push_back(Between(kHover, 1.0 - r_min, true, r_max - r_min, false, kHoverMin));
      regions.push_back(Above(kNone, r_max - r_min, true, kOrdered));
      break;
    case PerturbationTarget::kDrag:
      regions.push_back(Below(kNone, -n.drag_coefficient_Nspm, false, "drag_coefficient_Nspm >= 0"));
      break;
    case PerturbationTarget::kGustDuration:  // the air is calm nominally: d is the duration itself
      regions.push_back(Below(kNone, 0.0, false, "gust_duration_s >= 0 (0: no gust)"));
      break;
    default: break;
  }
  return regions;
}

double RegionProbability(const Distribution& d, const DispersionRegion& r) {
  if (r.lo == -kInf) return d.ProbabilityBelow(r.hi, r.hi_inclusive);
  if (r.hi == kInf) return d.ProbabilityAbove(r.lo, r.lo_inclusive);
  // P(d <= hi) - P(d < lo), each inclusivity as the region says.
  return std::max(0.0, d.ProbabilityBelow(r.hi, r.hi_inclusive) - d.ProbabilityBelow(r.lo, !r.lo_inclusive));
}

std::string DescribeRegion(const DispersionRegion& r) {
  if (r.lo == -kInf) return std::string("d ") + (r.hi_inclusive ? "<= " : "< ") + FormatDouble(r.hi);
  if (r.hi == kInf) return std::string("d ") + (r.lo_inclusive ? ">= " : "> ") + FormatDouble(r.lo);
  return FormatDouble(r.lo) + (r.lo_inclusive ? " <= d " : " < d ") + (r.hi_inclusive ? "<= " : "< ") +
         FormatDouble(r.hi);
}

namespace {

bool Contains(const DispersionRegion& r, double x) {
  return (r.lo < x || (r.lo_inclusive && r.lo == x)) && (r.hi > x || (r.hi_inclusive && r.hi == x));
}

// The regions whose union holds every value in [lo, hi] (infinite ends: the open half-lines), in
// the order they cover it; empty when some value of it lies in none.
std::vector<DispersionRegion> CoverOf(const std::vector<DispersionRegion>& regions, double lo, double hi) {
  std::vector<DispersionRegion> cover;
  double x = lo;
  bool open = std::isinf(lo);  // open: the values just above x are left to cover; else x itself too
  while (cover.size() <= regions.size()) {
    const DispersionRegion* next = nullptr;
    for (const DispersionRegion& r : regions) {
      const bool covers = open ? (r.lo <= x && r.hi > x) : Contains(r, x);
      if (covers && (next == nullptr || r.hi > next->hi)) next = &r;
    }
    if (next == nullptr) return {};
    cover.push_back(*next);
    if (next->hi > hi || (next->hi == hi && (next->hi_inclusive || std::isinf(hi)))) return cover;
    x = next->hi;
    open = next->hi_inclusive;
  }
  return {};
}

}  // namespace

Status CheckDispersionIsPhysicalSomewhere(const VehicleParams& nominal, PerturbationTarget target,
                                          const Distribution& distribution, const std::string& path) {
  const std::vector<DispersionRegion> cover =
      CoverOf(PlantRegions(nominal, target), distribution.SupportMin(), distribution.SupportMax());
  if (cover.empty()) return Status::Ok();
  bool physical_everywhere_broken = true;
  std::string regions, constraints;
  for (const DispersionRegion& r : cover) {
    physical_everywhere_broken = physical_everywhere_broken && r.effect == PlantEffect::kNotPhysical;
    regions += (regions.empty() ? "" : "; ") + DescribeRegion(r) + " breaks " + r.constraint;
    if (constraints.find(r.constraint) == std::string::npos) {
      constraints += (constraints.empty() ? "" : " and ") + r.constraint;
    }
  }
  return Status::BadInput(path + " = " + distribution.ToString() + ": every value leaves " +
                          (physical_everywhere_broken ? "no physical plant" : "no physical plant that can hover") +
                          " (" + regions + "). Violated constraint: some value of the dispersion keeps " + constraints);
}

Status CheckDispersionIsMostlyPhysical(const VehicleParams& nominal, PerturbationTarget target,
                                       const Distribution& distribution, const std::string& path) {
  double invalid = 0.0;
  std::string regions;
  for (const DispersionRegion& r : PlantRegions(nominal, target)) {
    if (r.effect != PlantEffect::kNotPhysical) continue;
    const double probability = RegionProbability(distribution, r);
    if (!(probability > 0.0)) continue;
    invalid += probability;
    regions += (regions.empty() ? "" : "; ") + DescribeRegion(r) + " breaks " + r.constraint;
  }
  if (invalid < kMaxInvalidProbability) return Status::Ok();
  return Status::BadInput(path + " = " + distribution.ToString() + ": P(an invalid plant) = " +
                          Probability(std::min(1.0, invalid)) + " (" + regions +
                          "), so most samples would be left out of every rate. Violated constraint: P(an invalid "
                          "plant) < " + Probability(kMaxInvalidProbability));
}

Status CheckPerturbationIsPhysical(const VehicleParams& nominal, const Perturbation& perturbation) {
  if (Status physical = PerturbedPlant(nominal, perturbation).IsPhysical("plant"); !physical.ok()) {
    return Status::BadInput("its plant is not physical: " + physical.message);
  }
  if (Status wind = PerturbedWind(perturbation).IsValid(); !wind.ok()) {
    return Status::BadInput("its wind is not physical: " + wind.message);
  }
  if (Status hover = PerturbedPlant(nominal, perturbation).CanHover("plant"); !hover.ok()) {
    return Status::BadInput("its plant cannot hover, so the case could only fail: " + hover.message);
  }
  return Status::Ok();
}

std::vector<std::string> DispersionWarnings(const VehicleParams& nominal,
                                            const std::vector<PerturbationSpec>& perturbations) {
  std::vector<std::string> lines;
  double log_all_valid = 0.0;  // log P(no target makes the sample invalid), the targets drawn independently
  bool any_invalid = false;
  for (const PerturbationSpec& p : perturbations) {
    double invalid = 0.0;
    for (const DispersionRegion& r : PlantRegions(nominal, p.target)) {
      const double probability = RegionProbability(p.distribution, r);
      if (!(probability >= kNegligibleProbability)) continue;  // noise: no run of any size meets it
      const bool physical = r.effect == PlantEffect::kNotPhysical;
      if (physical) invalid += probability;
      lines.push_back("monte_carlo.perturbations." + ToString(p.target) + " = " + DescribeDispersion(p) +
                      (physical ? " can leave no physical plant: " : " can leave a plant that cannot hover: ") +
                      "P(" + DescribeRegion(r) + ", which breaks " + r.constraint + ") = " + Probability(probability) +
                      (physical ? "; such samples are recorded as invalid_sample, not simulated and left out of "
                                  "every rate"
                                : " with the other targets nominal; such runs are flown and count as cannot_hover "
                                  "failures"));
    }
    if (invalid > 0.0) any_invalid = true;
    log_all_valid += std::log1p(-std::min(1.0, invalid));
  }
  if (any_invalid) {
    lines.push_back("P(a sample is invalid) = " + Probability(-std::expm1(log_all_valid)) +
                    " (the targets drawn independently, as pseudo_random draws them; sobol and latin_hypercube "
                    "come close)");
  }
  return lines;
}

}  // namespace perch
