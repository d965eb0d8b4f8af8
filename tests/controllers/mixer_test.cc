// Tests for controllers/mixer.h, checked through the rotor model itself: F_i = C_F omega_i^2,
// total thrust = sum F_i, moment M = (F3 + F4 - F1 - F2) L (engine/core/model.h).
#include "controllers/mixer.h"

#include <cmath>

#include <gtest/gtest.h>

namespace perch {
namespace {

struct Produced {
  double thrust_N, moment_Nm;
  double f[4];
};

// What the four commanded rotor speeds produce at steady state, computed here from the model's
// definitions rather than by the mixer's inverse.
Produced Produce(const VehicleParams& v, const RotorSpeeds& omega) {
  Produced p{};
  for (int i = 0; i < 4; ++i) p.f[i] = v.thrust_coefficient_Ns2 * omega[i] * omega[i];
  p.thrust_N = p.f[0] + p.f[1] + p.f[2] + p.f[3];
  p.moment_Nm = (p.f[2] + p.f[3] - p.f[0] - p.f[1]) * v.arm_length_m;
  return p;
}

// Rotor thrusts are of order 1 N: 1e-12 N (1e-13 N m at L = 0.075 m) covers the rounding of the
// square root and its square.
constexpr double kForceTolerance = 1e-12;
constexpr double kMomentTolerance = 1e-13;

TEST(MixerTest, ReproducesThrustAndMomentWithinTheLimits) {
  const VehicleParams v;
  for (const ThrustMoment& c : {ThrustMoment{2.3077, 0.0}, ThrustMoment{2.5, 0.05}, ThrustMoment{1.9, -0.04},
                                ThrustMoment{3.0, 0.06}}) {
    const Produced p = Produce(v, MixToRotorSpeeds(v, c));
    EXPECT_NEAR(p.thrust_N, c.thrust_N, kForceTolerance) << c.thrust_N << ", " << c.moment_Nm;
    EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance) << c.thrust_N << ", " << c.moment_Nm;
    // Pairs share their thrust: 1, 2 on the tail, 3, 4 on the nose.
    EXPECT_EQ(p.f[0], p.f[1]);
    EXPECT_EQ(p.f[2], p.f[3]);
  }
}

TEST(MixerTest, PositiveMomentSpinsTheNoseRotorsFaster) {
  const VehicleParams v;
  const RotorSpeeds omega = MixToRotorSpeeds(v, {2.3, 0.05});
  EXPECT_GT(omega[2], omega[0]);
  EXPECT_GT(omega[3], omega[1]);
}

TEST(MixerTest, HoverCommandGivesHoverSpeed) {
  const VehicleParams v;
  const double hover = std::sqrt(v.mass_kg * v.gravity_mps2 / 4.0 / v.thrust_coefficient_Ns2);
  for (const double w : MixToRotorSpeeds(v, {v.mass_kg * v.gravity_mps2, 0.0})) EXPECT_NEAR(w, hover, 1e-12);
}

TEST(MixerTest, SaturationAtTheTopKeepsTheMomentAndLowersTheCollective) {
  const VehicleParams v;
  const double f_max = 1.8 * v.mass_kg * v.gravity_mps2 / 4.0;  // 1.0385 N
  // 0.95 N per rotor and 0.1 N differential: the nose pair would need 1.05 N > F_max.
  const ThrustMoment c{3.8, 0.1 * 4.0 * v.arm_length_m};
  const Produced p = Produce(v, MixToRotorSpeeds(v, c));
  EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance);  // attitude first
  EXPECT_NEAR(p.f[2], f_max, kForceTolerance);               // the nose pair at its limit
  EXPECT_NEAR(p.f[0], f_max - 0.2, kForceTolerance);
  EXPECT_NEAR(p.thrust_N, 4.0 * (f_max - 0.1), kForceTolerance);  // less than asked
  EXPECT_LT(p.thrust_N, c.thrust_N);
}

TEST(MixerTest, SaturationAtTheBottomKeepsTheMomentAndRaisesTheCollective) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  const double f_min = 0.1 * v.mass_kg * v.gravity_mps2 / 4.0;
  // 0.1 N per rotor asked with a 0.1 N nose-down differential: the nose pair would go below F_min.
  const ThrustMoment c{0.4, -0.1 * 4.0 * v.arm_length_m};
  const Produced p = Produce(v, MixToRotorSpeeds(v, c));
  EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance);
  EXPECT_NEAR(p.f[2], f_min, kForceTolerance);
  EXPECT_NEAR(p.f[0], f_min + 0.2, kForceTolerance);
  EXPECT_GT(p.thrust_N, c.thrust_N);
}

TEST(MixerTest, ZeroOrNegativeThrustStopsTheRotors) {
  const VehicleParams v;  // F_min = 0
  for (const double thrust : {0.0, -1.0}) {
    for (const double w : MixToRotorSpeeds(v, {thrust, 0.0})) EXPECT_EQ(w, 0.0);
  }
}

TEST(MixerTest, ImpossibleMomentIsClippedToTheLargestAvailable) {
  VehicleParams v;
  v.min_thrust_ratio = 0.2;
  const double hover_N = v.mass_kg * v.gravity_mps2 / 4.0;
  const double f_max = 1.8 * hover_N, f_min = 0.2 * hover_N;
  // Largest moment: nose pair at F_max, tail pair at F_min (and the reverse).
  const double largest_Nm = 2.0 * (f_max - f_min) * v.arm_length_m;
  for (const double sign : {1.0, -1.0}) {
    const Produced p = Produce(v, MixToRotorSpeeds(v, {2.3, sign * 10.0}));
    EXPECT_NEAR(p.moment_Nm, sign * largest_Nm, kMomentTolerance) << sign;
    EXPECT_NEAR(p.f[sign > 0 ? 2 : 0], f_max, kForceTolerance);
    EXPECT_NEAR(p.f[sign > 0 ? 0 : 2], f_min, kForceTolerance);
  }
}

TEST(MixerTest, SpeedsNeverLeaveTheMotorLimits) {
  VehicleParams v;
  v.min_thrust_ratio = 0.05;
  for (double thrust = -2.0; thrust <= 8.0; thrust += 0.37) {
    for (double moment = -0.5; moment <= 0.5; moment += 0.031) {
      for (const double w : MixToRotorSpeeds(v, {thrust, moment})) {
        // 1e-12 rad/s: sqrt of a clamped value against sqrt of the limit.
        EXPECT_LE(w, v.MaxRotorSpeed() + 1e-12);
        EXPECT_GE(w, v.MinRotorSpeed() - 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace perch
