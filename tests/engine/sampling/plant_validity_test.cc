// Tests for engine/plant_validity.h: the values of each dispersed target that leave no physical plant
// or one that cannot hover, checked against the plant the run builds (PerturbedPlant); their
// probabilities against closed forms; the load-time refusal of a dispersion that is non-physical
// everywhere; and `perch validate`'s warning text.
#include "engine/sampling/plant_validity.h"

#include <cmath>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

double Phi(double x) { return boost::math::cdf(boost::math::normal_distribution<double>(), x); }

// The region a dispersion value d of `target` falls in (by the plant the run builds): 0 physical and
// can hover, 1 not physical, 2 cannot hover.
int Classify(const VehicleParams& nominal, PerturbationTarget target, double d) {
  Perturbation p{};
  p[static_cast<std::size_t>(target)] = d;
  if (!PerturbedPlant(nominal, p).IsPhysical("plant").ok() || !PerturbedWind(p).IsValid().ok()) return 1;
  return PerturbedPlant(nominal, p).CanHover("plant").ok() ? 0 : 2;
}

int RegionOf(const std::vector<DispersionRegion>& regions, double d) {
  for (const DispersionRegion& r : regions) {
    const bool above = r.lo_inclusive ? d >= r.lo : d > r.lo;
    const bool below = r.hi_inclusive ? d <= r.hi : d < r.hi;
    if (above && below) return r.effect == PlantEffect::kNotPhysical ? 1 : 2;
  }
  return 0;
}

TEST(PlantValidityTest, RegionsAgreeWithThePlantTheRunBuilds) {
  VehicleParams floor;  // with a motor floor, so the light-plant regions exist too
  floor.min_thrust_ratio = 0.3;
  for (const VehicleParams& nominal : {VehicleParams{}, floor}) {
    for (std::size_t t = 0; t < kPerturbationCount; ++t) {
      const auto target = static_cast<PerturbationTarget>(t);
      const std::vector<DispersionRegion> regions = PlantRegions(nominal, target);
      // A scan over +-3 nominal values (or +-3 for targets with nominal 0), away from the ulp-close
      // boundaries themselves.
      double scale = 3.0;
      switch (target) {
        case PerturbationTarget::kMass: scale = 3 * nominal.mass_kg; break;
        case PerturbationTarget::kInertia: scale = 3 * nominal.inertia_kgm2; break;
        case PerturbationTarget::kThrustCoefficient: scale = 3 * nominal.thrust_coefficient_Ns2; break;
        case PerturbationTarget::kMotorGain: scale = 3 * nominal.motor_gain_per_s; break;
        default: break;
      }
      for (int i = -1000; i <= 1000; ++i) {
        const double d = scale * (i + 0.3183) / 1000.0;
        EXPECT_EQ(RegionOf(regions, d), Classify(nominal, target, d))
            << ToString(target) << " d = " << d << " min_thrust_ratio " << nominal.min_thrust_ratio;
      }
    }
  }
}

TEST(PlantValidityTest, ProbabilitiesAreTheDistributionsMassOnTheRegion) {
  const VehicleParams nominal;
  const std::vector<DispersionRegion> mass = PlantRegions(nominal, PerturbationTarget::kMass);
  ASSERT_EQ(mass.size(), 2u);
  // The example: P(mass <= 0) = Phi(-(0.235 + 0) / 0.2) and P(too heavy) = 1 - Phi(0.188 / 0.2).
  const Distribution normal = Distribution::Normal(0.0, 0.2);
  EXPECT_NEAR(RegionProbability(normal, mass[0]), Phi(-0.235 / 0.2), 1e-15);
  EXPECT_NEAR(RegionProbability(normal, mass[0]), 0.11999, 1e-5);
  EXPECT_NEAR(RegionProbability(normal, mass[1]), 1.0 - Phi(0.235 * 0.8 / 0.2), 1e-14);
  // Uniform: the fraction of its interval. [-0.4, 0]: (0.4 - 0.235) / 0.4.
  EXPECT_NEAR(RegionProbability(Distribution::Uniform(-0.4, 0.0), mass[0]), 0.165 / 0.4, 1e-15);
  EXPECT_EQ(RegionProbability(Distribution::Uniform(-0.2, 0.1), mass[0]), 0.0);
  // Truncated normal: the truncated mass, (Phi(-0.235 / 0.2) - Phi(-0.5 / 0.2)) / (Phi(0.5/0.2) - Phi(-0.5/0.2)).
  const Distribution truncated = Distribution::TruncatedNormal(0.0, 0.2, -0.5, 0.5);
  EXPECT_NEAR(RegionProbability(truncated, mass[0]),
              (Phi(-0.235 / 0.2) - Phi(-2.5)) / (Phi(2.5) - Phi(-2.5)), 1e-14);
  // Fixed: 0 or 1, with the boundary where the plant's check puts it.
  EXPECT_EQ(RegionProbability(Distribution::Fixed(-0.235), mass[0]), 1.0);
  EXPECT_EQ(RegionProbability(Distribution::Fixed(-0.2), mass[0]), 0.0);
  // A tail far out keeps its digits.
  EXPECT_NEAR(RegionProbability(Distribution::Normal(0.0, 0.01), mass[0]) / Phi(-23.5), 1.0, 1e-10);
}

TEST(PlantValidityTest, ADispersionNonPhysicalEverywhereIsRefusedNamingItsPath) {
  const VehicleParams nominal;
  Status status;
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMass, Distribution::Uniform(-0.5, -0.3),
                                                  "monte_carlo.perturbations.mass_kg")));
  EXPECT_EQ(status.message, "monte_carlo.perturbations.mass_kg = Uniform{min: -0.5, max: -0.3}: every value leaves no physical "
                   "plant (d <= -0.235 breaks mass_kg > 0). Violated constraint: some value of the dispersion keeps "
                   "mass_kg > 0");
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kInertia, Distribution::Fixed(-0.002),
                                                  "x")));
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kDrag,
                                                  Distribution::TruncatedNormal(-1, 0.1, -2, -0.5), "x")));
  // Partly physical, or a normal's unbounded support: loaded (validate warns).
  EXPECT_TRUE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMass, Distribution::Uniform(-0.5, 0.0),
                                                 "x")));
  EXPECT_TRUE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMass, Distribution::Normal(-10, 0.1),
                                                 "x")));
  // Issue 14: too heavy everywhere, or no plant that can hover by two regions together, is refused
  // too: every sample would be a failure by construction.
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMass, Distribution::Uniform(0.3, 0.4),
                                                  "x")));
  EXPECT_EQ(status.message, "x = Uniform{min: 0.3, max: 0.4}: every value leaves no physical plant that can hover (d >= 0.188 "
                   "breaks max_thrust_ratio > 1 (the rotors must be able to hover)). Violated constraint: some value "
                   "of the dispersion keeps max_thrust_ratio > 1 (the rotors must be able to hover)");
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMaxThrustRatio,
                                                  Distribution::Uniform(-3, -1), "x")));
  EXPECT_THAT(status.message, HasSubstr("(d <= -1.8 breaks max_thrust_ratio > 0; -1.8 < d <= -0.8 breaks max_thrust_ratio > 1"));
  EXPECT_FALSE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMaxThrustRatio,
                                                  Distribution::Fixed(-0.8), "x")));
  // One value that flies is enough: the end of the cannot-hover region is inclusive, just past it is not.
  EXPECT_TRUE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMaxThrustRatio,
                                                 Distribution::Uniform(-3, -0.79), "x")));
  EXPECT_TRUE(IsOk(status = CheckDispersionIsPhysicalSomewhere(nominal, PerturbationTarget::kMass,
                                                 Distribution::TruncatedNormal(0.3, 0.1, 0.1, 0.4), "x")));
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kMass)] = -0.3;
  EXPECT_FALSE(IsOk(status = CheckPerturbationIsPhysical(nominal, p)));
  EXPECT_THAT(status.message, HasSubstr("its plant is not physical: plant.mass_kg = -0.065"));
  p[static_cast<std::size_t>(PerturbationTarget::kMass)] = 0.3;  // physical, too heavy to hover
  EXPECT_FALSE(IsOk(status = CheckPerturbationIsPhysical(nominal, p)));
  EXPECT_THAT(status.message, HasSubstr("its plant cannot hover, so the case could only fail: plant.max_thrust_ratio = "));
}

TEST(PlantValidityTest, WarningsStateEachProbabilityAndTheTotal) {
  const VehicleParams nominal;
  const std::vector<PerturbationSpec> specs = {{PerturbationTarget::kU0, Distribution::Uniform(-0.3, 0.3)},
                                               {PerturbationTarget::kMass, Distribution::Normal(0.0, 0.2)},
                                               {PerturbationTarget::kInertia, Distribution::Uniform(-0.003, 0.0)}};
  const std::vector<std::string> lines = DispersionWarnings(nominal, specs);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "monte_carlo.perturbations.mass_kg = Normal{mean: 0, stddev: 0.2} can leave no physical plant: "
                      "P(d <= -0.235, which breaks mass_kg > 0) = 0.1200; such samples are recorded as invalid_sample, "
                      "not simulated and left out of every rate");
  EXPECT_THAT(lines[1], HasSubstr("can leave a plant that cannot hover: P(d >= 0.188, which breaks max_thrust_ratio > 1"));
  EXPECT_THAT(lines[1], HasSubstr(") = 0.1736 with the other targets nominal"));
  EXPECT_THAT(lines[2], HasSubstr("P(d <= -0.002, which breaks inertia_kgm2 > 0) = 0.3333"));
  const double total = 1.0 - (1.0 - Phi(-0.235 / 0.2)) * (1.0 - 1.0 / 3.0);
  char expected[32];
  std::snprintf(expected, sizeof(expected), "%.4f", total);
  EXPECT_THAT(lines[3], HasSubstr(std::string("P(a sample is invalid) = ") + expected));
  EXPECT_TRUE(DispersionWarnings(nominal, {{PerturbationTarget::kU0, Distribution::Normal(0.0, 1.0)}}).empty());
}

// Issue 26: validate printed three warnings about a 2.75e-89 chance of an invalid plant. A region
// below kNegligibleProbability (1e-12) is noise, and so is the total it would make.
TEST(PlantValidityTest, NegligibleProbabilitiesAreNotWarnedAbout) {
  const VehicleParams nominal;
  // P(d <= -0.235) for a normal of stddev 0.01: Phi(-23.5), about 1e-122.
  EXPECT_TRUE(DispersionWarnings(nominal, {{PerturbationTarget::kMass, Distribution::Normal(0.0, 0.01)}}).empty());
  // Stddev 0.0335: P(d <= -0.235) = Phi(-7.01) = 1.2e-12, just above the threshold: warned (and the
  // cannot-hover region d >= 0.188, Phi(-5.61) = 1e-8), with the total.
  const std::vector<std::string> lines =
      DispersionWarnings(nominal, {{PerturbationTarget::kMass, Distribution::Normal(0.0, 0.0335)}});
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_THAT(lines[0], HasSubstr("can leave no physical plant: P(d <= -0.235, which breaks mass_kg > 0) = 1.1"));
  EXPECT_THAT(lines[2], HasSubstr("P(a sample is invalid) = 1.1"));
}

}  // namespace
}  // namespace perch
