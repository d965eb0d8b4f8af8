// Tests for controllers/mixer.h, checked through the rotor model itself: F_i = C_F omega_i^2,
// total thrust = sum F_i, moment M = (F3 + F4 - F1 - F2) L (engine/core/model.h). The mixer's
// derivative against central differences of MixToRotorSpeeds, inside the limits and on each
// saturated branch, and its one-sided values at the kinks.
#include "controllers/mixer.h"

#include <cmath>
#include <cstddef>
#include <string>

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

// Central differences of MixToRotorSpeeds in thrust and in moment, rotor by rotor.
struct Differences {
  double by_thrust[4], by_moment[4];
};
Differences CentralDifferences(const VehicleParams& v, const ThrustMoment& c) {
  // Steps of ~1e-6 N and 1e-7 N m: far below any clamp distance the commands below keep, large
  // enough that the rounding of omega (~1e-14 of ~2000 rad/s) stays out of the quotient.
  const double dT = 1e-6, dM = 1e-7;
  const RotorSpeeds t_up = MixToRotorSpeeds(v, {c.thrust_N + dT, c.moment_Nm});
  const RotorSpeeds t_down = MixToRotorSpeeds(v, {c.thrust_N - dT, c.moment_Nm});
  const RotorSpeeds m_up = MixToRotorSpeeds(v, {c.thrust_N, c.moment_Nm + dM});
  const RotorSpeeds m_down = MixToRotorSpeeds(v, {c.thrust_N, c.moment_Nm - dM});
  Differences d{};
  for (std::size_t i = 0; i < 4; ++i) {
    d.by_thrust[i] = (t_up[i] - t_down[i]) / (2.0 * dT);
    d.by_moment[i] = (m_up[i] - m_down[i]) / (2.0 * dM);
  }
  return d;
}

void ExpectDerivativeMatchesDifferences(const VehicleParams& v, const ThrustMoment& c) {
  SCOPED_TRACE("T = " + std::to_string(c.thrust_N) + " N, M = " + std::to_string(c.moment_Nm) + " N m");
  const MixerDerivative d = DifferentiateMix(v, c);
  const Differences numeric = CentralDifferences(v, c);
  for (std::size_t i = 0; i < 4; ++i) {
    // d omega / dT is ~500 rad/s per N and d omega / dM ~5000 rad/s per N m; the quotients'
    // truncation (second derivative times step^2) and rounding (1e-13 rad/s / 1e-7) are below
    // 1e-5 relative, so 1e-5 relative plus 1e-6 absolute for the entries that are zero.
    EXPECT_NEAR(d.SpeedByThrust(i), numeric.by_thrust[i], 1e-6 + 1e-5 * std::abs(numeric.by_thrust[i])) << i;
    EXPECT_NEAR(d.SpeedByMoment(i), numeric.by_moment[i], 1e-6 + 1e-5 * std::abs(numeric.by_moment[i])) << i;
  }
}

TEST(MixerTest, DerivativeSpeedsAreTheMixedSpeeds) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  for (const ThrustMoment& c : {ThrustMoment{2.3, 0.0}, ThrustMoment{3.8, 0.03}, ThrustMoment{0.4, -0.03},
                                ThrustMoment{2.3, 10.0}, ThrustMoment{-1.0, 0.0}}) {
    const RotorSpeeds mixed = MixToRotorSpeeds(v, c);
    const MixerDerivative d = DifferentiateMix(v, c);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.speeds[i], mixed[i]) << i;
  }
}

TEST(MixerTest, DerivativeMatchesCentralDifferencesWithinTheLimits) {
  const VehicleParams v;
  for (const ThrustMoment& c : {ThrustMoment{2.3077, 0.0}, ThrustMoment{2.5, 0.05}, ThrustMoment{1.9, -0.04},
                                ThrustMoment{3.0, 0.06}}) {
    ExpectDerivativeMatchesDifferences(v, c);
    const MixerDerivative d = DifferentiateMix(v, c);
    // Unsaturated: dF_i/dT = 1/4 for all, dF_i/dM = -+1/(4L) on tail and nose.
    EXPECT_EQ(d.dforce_dthrust_per_N, 0.25);
    EXPECT_EQ(d.dforce_dmoment_per_m[0], -1.0 / (4.0 * v.arm_length_m));
    EXPECT_EQ(d.dforce_dmoment_per_m[3], 1.0 / (4.0 * v.arm_length_m));
  }
}

// The collective shifted down (the nose pair at F_max) or up (the nose pair at F_min): the thrust
// no longer moves the rotors, and the moment moves only the pair that is not at its limit, by
// twice the free pair's share.
TEST(MixerTest, DerivativeOnTheShiftedCollectiveBranches) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  const ThrustMoment high{3.8, 0.1 * 4.0 * v.arm_length_m};  // as in SaturationAtTheTop...
  const ThrustMoment low{0.4, -0.1 * 4.0 * v.arm_length_m};  // as in SaturationAtTheBottom...
  for (const ThrustMoment& c : {high, low}) {
    ExpectDerivativeMatchesDifferences(v, c);
    const MixerDerivative d = DifferentiateMix(v, c);
    EXPECT_EQ(d.dforce_dthrust_per_N, 0.0);
    EXPECT_EQ(d.SpeedByMoment(2), 0.0);  // the nose pair stays at its limit
    EXPECT_EQ(d.dforce_dmoment_per_m[0], -2.0 / (4.0 * v.arm_length_m));
  }
}

// A moment beyond the rotor range: the differential is clipped and only the collective's free
// part, if any, is left; here the collective is clamped too, so nothing moves.
TEST(MixerTest, DerivativeOfAnImpossibleMomentIsZero) {
  VehicleParams v;
  v.min_thrust_ratio = 0.2;
  for (const double sign : {1.0, -1.0}) {
    const ThrustMoment c{2.3, sign * 10.0};
    ExpectDerivativeMatchesDifferences(v, c);
    const MixerDerivative d = DifferentiateMix(v, c);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(d.SpeedByThrust(i), 0.0) << i;
      EXPECT_EQ(d.SpeedByMoment(i), 0.0) << i;
    }
  }
}

// A rotor commanded to no thrust (F_min = 0): the square root's derivative is infinite at zero,
// the branch taken (a stopped rotor, omega = sqrt(max(F, 0) / C_F)) gives zero instead.
TEST(MixerTest, DerivativeOfAStoppedRotorIsZero) {
  const VehicleParams v;  // F_min = 0
  for (const double thrust : {0.0, -1.0}) {
    const MixerDerivative d = DifferentiateMix(v, {thrust, 0.0});
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(d.dspeed_dforce_radps_per_N[i], 0.0) << i;
      EXPECT_EQ(d.SpeedByThrust(i), 0.0) << i;
    }
  }
  // Just above zero the derivative is 1 / (2 C_F omega), large but finite.
  ExpectDerivativeMatchesDifferences(v, {0.4, 0.0});
}

}  // namespace
}  // namespace perch
