// Tests for engine/core/vehicle.h: the derived hover and limit quantities against their closed forms,
// and each rejected parameter with its message.
#include "engine/core/vehicle.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

TEST(VehicleTest, DefaultsAreThePapersTableOne) {
  const VehicleParams v;
  EXPECT_EQ(v.mass_kg, 0.235);
  EXPECT_EQ(v.inertia_kgm2, 0.002);
  EXPECT_EQ(v.arm_length_m, 0.075);
  EXPECT_EQ(v.gravity_mps2, 9.82);
  EXPECT_EQ(v.thrust_coefficient_Ns2, 0.0015);
  EXPECT_EQ(v.moment_coefficient_Nms2, 0.0002);
  EXPECT_EQ(v.motor_gain_per_s, 20.0);
  EXPECT_EQ(v.max_thrust_ratio, 1.8);  // section 3.3
}

TEST(VehicleTest, DerivedQuantitiesMatchClosedForms) {
  const VehicleParams v;
  const double hover_N = 0.235 * 9.82 / 4.0;  // 0.576925 N per rotor
  // 1e-15 N / 1e-12 rad/s: the same products, rounded in another order.
  EXPECT_NEAR(v.HoverThrustPerRotorN(), hover_N, 1e-15);
  EXPECT_NEAR(v.MaxThrustPerRotorN(), 1.8 * hover_N, 1e-15);
  EXPECT_EQ(v.MinThrustPerRotorN(), 0.0);
  EXPECT_NEAR(v.HoverRotorSpeed(), std::sqrt(hover_N / 0.0015), 1e-12);  // 19.61 rad/s
  EXPECT_NEAR(v.HoverRotorSpeed(), 19.6116, 1e-4);
  EXPECT_NEAR(v.MaxRotorSpeed(), std::sqrt(1.8) * v.HoverRotorSpeed(), 1e-12);
  EXPECT_EQ(v.MinRotorSpeed(), 0.0);
  VehicleParams floor = v;
  floor.min_thrust_ratio = 0.25;
  EXPECT_NEAR(floor.MinRotorSpeed(), 0.5 * v.HoverRotorSpeed(), 1e-12);
}

TEST(VehicleTest, RejectsEachInvalidParameter) {
  struct BadCase { void (*apply)(VehicleParams*); const char* message; };
  const BadCase cases[] = {
      {[](VehicleParams* v) { v->mass_kg = -1; }, "vehicle.mass_kg = -1. Violated constraint: mass_kg > 0"},
      {[](VehicleParams* v) { v->inertia_kgm2 = 0; }, "vehicle.inertia_kgm2 = 0. Violated constraint: inertia_kgm2 > 0"},
      {[](VehicleParams* v) { v->arm_length_m = std::numeric_limits<double>::quiet_NaN(); },
       "vehicle.arm_length_m = nan. Violated constraint: arm_length_m > 0"},
      {[](VehicleParams* v) { v->gravity_mps2 = std::numeric_limits<double>::infinity(); },
       "vehicle.gravity_mps2 = inf. Violated constraint: gravity_mps2 > 0"},
      {[](VehicleParams* v) { v->thrust_coefficient_Ns2 = 0; },
       "vehicle.thrust_coefficient_Ns2 = 0. Violated constraint: thrust_coefficient_Ns2 > 0"},
      {[](VehicleParams* v) { v->motor_gain_per_s = -20; },
       "vehicle.motor_gain_per_s = -20. Violated constraint: motor_gain_per_s > 0"},
      {[](VehicleParams* v) { v->moment_coefficient_Nms2 = -0.5; },
       "vehicle.moment_coefficient_Nms2 = -0.5. Violated constraint: moment_coefficient_Nms2 >= 0"},
      {[](VehicleParams* v) { v->min_thrust_ratio = 1.0; },
       "vehicle.min_thrust_ratio = 1. Violated constraint: 0 <= min_thrust_ratio < 1"},
      {[](VehicleParams* v) { v->max_thrust_ratio = 0.9; },
       "vehicle.max_thrust_ratio = 0.9. Violated constraint: max_thrust_ratio > 1 (the rotors must be able to hover)"},
  };
  for (const BadCase& bad : cases) {
    VehicleParams v;
    bad.apply(&v);
    Status status;
    EXPECT_FALSE(IsOk(status = v.IsValid())) << bad.message;
    EXPECT_THAT(status.message, HasSubstr(bad.message));
  }
  Status status;
  EXPECT_TRUE(IsOk(status = VehicleParams{}.IsValid()));
}

// A dispersed plant is judged in two steps: is it a plant at all (else invalid_sample), and can it
// hover (else cannot_hover, flown and failed).
TEST(VehicleTest, PhysicalAndAbleToHoverAreTwoChecksNamingTheirPath) {
  Status status;
  VehicleParams heavy;
  heavy.max_thrust_ratio = 0.9;
  EXPECT_TRUE(IsOk(status = heavy.IsPhysical("plant")));
  EXPECT_FALSE(IsOk(status = heavy.CanHover("plant")));
  EXPECT_EQ(status.message, "plant.max_thrust_ratio = 0.9. Violated constraint: max_thrust_ratio > 1 (the rotors must be able "
                   "to hover)");
  VehicleParams light;
  light.min_thrust_ratio = 1.2;
  EXPECT_TRUE(IsOk(status = light.IsPhysical("plant")));
  EXPECT_FALSE(IsOk(status = light.CanHover("plant")));
  EXPECT_THAT(status.message, HasSubstr("plant.min_thrust_ratio = 1.2. Violated constraint: min_thrust_ratio < 1"));
  VehicleParams inverted;
  inverted.min_thrust_ratio = 2.0;
  EXPECT_FALSE(IsOk(status = inverted.IsPhysical("plant")));
  EXPECT_EQ(status.message, "plant.min_thrust_ratio = 2. Violated constraint: min_thrust_ratio < max_thrust_ratio");
  VehicleParams hollow;
  hollow.mass_kg = -0.065;
  EXPECT_FALSE(IsOk(status = hollow.IsPhysical("plant")));
  EXPECT_EQ(status.message, "plant.mass_kg = -0.065. Violated constraint: mass_kg > 0");
}

}  // namespace
}  // namespace perch
