// Tests for engine/core/perturbation.h: each target moves exactly its own state component or plant
// parameter, a dispersion leaves the plan and the nominal vehicle alone, and mass or C_F
// dispersions keep the plant's rotor-speed limits (motor limits are the motors', not the frame's).
#include "engine/core/perturbation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

Plan DefaultPlan() {
  Plan plan;
  Status status;
  EXPECT_TRUE(IsOk(status = Plan::Build(VehicleParams{}, PlanOptions{}, &plan)));
  return plan;
}

Perturbation Only(PerturbationTarget target, double value) {
  Perturbation p{};
  p[static_cast<std::size_t>(target)] = value;
  return p;
}

TEST(PerturbationTest, NamesRoundTripAndCarryUnits) {
  const char* expected[kPerturbationCount] = {
      "x0_m", "z0_m", "pitch0_rad", "u0_mps", "w0_mps", "q0_radps", "rotor_speed0_radps", "mass_kg",
      "inertia_kgm2", "motor_gain_per_s", "thrust_coefficient_Ns2", "max_thrust_ratio", "min_thrust_ratio",
      "drag_coefficient_Nspm", "wind_u_mps", "wind_w_mps", "gust_u_mps", "gust_w_mps", "gust_start_s",
      "gust_duration_s"};
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto target = static_cast<PerturbationTarget>(i);
    EXPECT_EQ(ToString(target), expected[i]);
    PerturbationTarget parsed = PerturbationTarget::kCount;
    ASSERT_TRUE(FromString(expected[i], &parsed)) << expected[i];
    EXPECT_EQ(parsed, target);
    const bool plant = i >= static_cast<std::size_t>(PerturbationTarget::kMass) &&
                       i <= static_cast<std::size_t>(PerturbationTarget::kDrag);
    EXPECT_EQ(IsVehicleParameter(target), plant) << expected[i];
    EXPECT_EQ(IsWindParameter(target), i > static_cast<std::size_t>(PerturbationTarget::kDrag)) << expected[i];
  }
  PerturbationTarget untouched = PerturbationTarget::kZ0;
  EXPECT_FALSE(FromString("u0", &untouched));  // the unit is part of the name
  EXPECT_EQ(untouched, PerturbationTarget::kZ0);
}

TEST(PerturbationTest, EachStateTargetMovesOnlyItsComponent) {
  const Plan plan = DefaultPlan();
  const RotorSpeeds rotors = {11.0, 12.0, 25.0, 26.0};
  const State nominal = PerturbedInitialState(plan, rotors, Perturbation{});
  // No perturbation: the planned start, the given rotors.
  EXPECT_EQ(nominal[kX], plan.start().x_m);
  EXPECT_EQ(nominal[kZ], plan.start().z_m);
  EXPECT_EQ(nominal[kU], plan.start().u_mps);
  EXPECT_EQ(nominal[kW], plan.start().w_mps);
  EXPECT_EQ(nominal[kPitch], 0.0);
  EXPECT_EQ(nominal[kQ], 0.0);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(nominal[kRotor1 + i], rotors[i]);

  struct Mapping { PerturbationTarget target; std::vector<std::size_t> components; };
  const Mapping mappings[] = {
      {PerturbationTarget::kX0, {kX}},         {PerturbationTarget::kZ0, {kZ}},
      {PerturbationTarget::kPitch0, {kPitch}}, {PerturbationTarget::kU0, {kU}},
      {PerturbationTarget::kW0, {kW}},         {PerturbationTarget::kQ0, {kQ}},
      {PerturbationTarget::kRotorSpeed0, {kRotor1, kRotor2, kRotor3, kRotor4}},
  };
  const double delta = 0.125;  // exact in binary: sums are exact where the operands allow
  for (const Mapping& m : mappings) {
    const State s = PerturbedInitialState(plan, rotors, Only(m.target, delta));
    for (std::size_t i = 0; i < kStateSize; ++i) {
      const bool moved = std::find(m.components.begin(), m.components.end(), i) != m.components.end();
      EXPECT_EQ(s[i], nominal[i] + (moved ? delta : 0.0)) << ToString(m.target) << " component " << i;
    }
  }
  // Plant parameters do not touch the initial state.
  for (std::size_t t = static_cast<std::size_t>(PerturbationTarget::kMass); t < kPerturbationCount; ++t) {
    EXPECT_EQ(PerturbedInitialState(plan, rotors, Only(static_cast<PerturbationTarget>(t), 0.01)), nominal);
  }
}

TEST(PerturbationTest, EachParameterTargetMovesOnlyItsParameter) {
  const VehicleParams nominal;
  const VehicleParams same = PerturbedPlant(nominal, Perturbation{});
  EXPECT_EQ(same.mass_kg, nominal.mass_kg);
  EXPECT_EQ(same.max_thrust_ratio, nominal.max_thrust_ratio);  // bit for bit without a dispersion
  EXPECT_EQ(same.min_thrust_ratio, nominal.min_thrust_ratio);

  const VehicleParams inertia = PerturbedPlant(nominal, Only(PerturbationTarget::kInertia, 1e-4));
  EXPECT_EQ(inertia.inertia_kgm2, nominal.inertia_kgm2 + 1e-4);
  EXPECT_EQ(inertia.mass_kg, nominal.mass_kg);
  EXPECT_EQ(inertia.max_thrust_ratio, nominal.max_thrust_ratio);

  const VehicleParams gain = PerturbedPlant(nominal, Only(PerturbationTarget::kMotorGain, -5.0));
  EXPECT_EQ(gain.motor_gain_per_s, 15.0);
  EXPECT_EQ(gain.inertia_kgm2, nominal.inertia_kgm2);

  const VehicleParams mass = PerturbedPlant(nominal, Only(PerturbationTarget::kMass, 0.02));
  EXPECT_EQ(mass.mass_kg, nominal.mass_kg + 0.02);
  EXPECT_EQ(mass.thrust_coefficient_Ns2, nominal.thrust_coefficient_Ns2);
  EXPECT_EQ(mass.inertia_kgm2, nominal.inertia_kgm2);

  const VehicleParams cf = PerturbedPlant(nominal, Only(PerturbationTarget::kThrustCoefficient, 1e-4));
  EXPECT_EQ(cf.thrust_coefficient_Ns2, nominal.thrust_coefficient_Ns2 + 1e-4);
  EXPECT_EQ(cf.mass_kg, nominal.mass_kg);
}

TEST(PerturbationTest, MassAndThrustCoefficientDispersionsKeepTheRotorSpeedLimits) {
  VehicleParams nominal;
  nominal.min_thrust_ratio = 0.1;  // a non-zero lower limit, so that both limits are checked
  const double omega_max = std::sqrt(1.8 * nominal.mass_kg * nominal.gravity_mps2 / 4.0 / nominal.thrust_coefficient_Ns2);
  const double omega_min = std::sqrt(0.1 * nominal.mass_kg * nominal.gravity_mps2 / 4.0 / nominal.thrust_coefficient_Ns2);
  for (const Perturbation& p : {Only(PerturbationTarget::kMass, 0.03), Only(PerturbationTarget::kMass, -0.03),
                                Only(PerturbationTarget::kThrustCoefficient, 2e-4)}) {
    const VehicleParams plant = PerturbedPlant(nominal, p);
    // 1e-12 relative: the ratios are re-expressed through products and quotients, a few ulps each.
    EXPECT_NEAR(plant.MaxRotorSpeed(), omega_max, 1e-12 * omega_max);
    EXPECT_NEAR(plant.MinRotorSpeed(), omega_min, 1e-12 * omega_max);
    // The thrust the motors can give at full speed then follows the plant's own C_F.
    EXPECT_NEAR(plant.MaxThrustPerRotorN(), plant.thrust_coefficient_Ns2 * omega_max * omega_max, 1e-12);
  }
  // The heavier plant has a lower thrust-to-weight ratio at the same motor limit.
  EXPECT_LT(PerturbedPlant(nominal, Only(PerturbationTarget::kMass, 0.03)).max_thrust_ratio, 1.8);
}

TEST(PerturbationTest, RatioDispersionsMoveTheRotorSpeedLimits) {
  const VehicleParams nominal;
  const double hover_N = nominal.mass_kg * nominal.gravity_mps2 / 4.0;
  const VehicleParams up = PerturbedPlant(nominal, Only(PerturbationTarget::kMaxThrustRatio, 0.2));
  EXPECT_NEAR(up.MaxRotorSpeed(), std::sqrt(2.0 * hover_N / nominal.thrust_coefficient_Ns2), 1e-12);
  EXPECT_NEAR(up.max_thrust_ratio, 2.0, 1e-14);
  const VehicleParams floor = PerturbedPlant(nominal, Only(PerturbationTarget::kMinThrustRatio, 0.05));
  EXPECT_NEAR(floor.MinRotorSpeed(), std::sqrt(0.05 * hover_N / nominal.thrust_coefficient_Ns2), 1e-12);

  // Combined with a mass change: the limit is the dispersed nominal rotor speed, not a ratio of
  // the heavier plant's hover thrust.
  Perturbation both = Only(PerturbationTarget::kMaxThrustRatio, 0.2);
  both[static_cast<std::size_t>(PerturbationTarget::kMass)] = 0.05;
  const VehicleParams combined = PerturbedPlant(nominal, both);
  EXPECT_NEAR(combined.MaxRotorSpeed(), std::sqrt(2.0 * hover_N / nominal.thrust_coefficient_Ns2), 1e-12);
}

TEST(PerturbationTest, NominalValueIsThePlantParameterAndNoneForStateOrAir) {
  VehicleParams v;
  EXPECT_EQ(NominalValue(v, PerturbationTarget::kMass), v.mass_kg);
  EXPECT_EQ(NominalValue(v, PerturbationTarget::kInertia), v.inertia_kgm2);
  EXPECT_EQ(NominalValue(v, PerturbationTarget::kMaxThrustRatio), v.max_thrust_ratio);
  EXPECT_EQ(NominalValue(v, PerturbationTarget::kDrag), v.drag_coefficient_Nspm);
  for (std::size_t i = 0; i < kPerturbationCount; ++i) {
    const auto t = static_cast<PerturbationTarget>(i);
    EXPECT_EQ(NominalValue(v, t).has_value(), IsVehicleParameter(t)) << ToString(t);
  }
}

}  // namespace
}  // namespace perch
