// Tests for controllers/mixer.h, checked through the rotor model itself: F_i = C_F omega_i^2,
// total thrust = sum F_i, moment M = (F3 + F4 - F1 - F2) L (engine/core/model.h). Both mixers
// (per_rotor_clip, moment_first): what they share inside the limits, how each saturates, and each
// one's derivative against central differences of MixToRotorSpeeds, inside the limits and on each
// saturated branch, with its one-sided values at the kinks.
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

constexpr MixerKind kBothMixers[] = {MixerKind::kPerRotorClip, MixerKind::kMomentFirst};
constexpr MixerKind kPerRotorClip = MixerKind::kPerRotorClip;
constexpr MixerKind kMomentFirst = MixerKind::kMomentFirst;

TEST(MixerTest, BothReproduceThrustAndMomentWithinTheLimits) {
  const VehicleParams v;
  for (const MixerKind mixer : kBothMixers) {
    for (const ThrustMoment& c : {ThrustMoment{2.3077, 0.0}, ThrustMoment{2.5, 0.05}, ThrustMoment{1.9, -0.04},
                                  ThrustMoment{3.0, 0.06}}) {
      const Produced p = Produce(v, MixToRotorSpeeds(mixer, v, c));
      EXPECT_NEAR(p.thrust_N, c.thrust_N, kForceTolerance) << ToString(mixer) << " " << c.thrust_N;
      EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance) << ToString(mixer) << " " << c.moment_Nm;
      // Pairs share their thrust: 1, 2 on the tail, 3, 4 on the nose.
      EXPECT_EQ(p.f[0], p.f[1]);
      EXPECT_EQ(p.f[2], p.f[3]);
    }
  }
}

// Inside the limits the two mixers are one function: a study that never saturates gives the same
// runs bit for bit with either.
TEST(MixerTest, BothAreBitIdenticalWithinTheLimits) {
  const VehicleParams v;
  int inside = 0;
  for (double thrust = 0.5; thrust <= 3.5; thrust += 0.173) {
    for (double moment = -0.05; moment <= 0.05; moment += 0.0071) {
      const RotorSpeeds clip = MixToRotorSpeeds(kPerRotorClip, v, {thrust, moment});
      const RotorSpeeds first = MixToRotorSpeeds(kMomentFirst, v, {thrust, moment});
      const double half_differential_N = std::abs(moment) / (4.0 * v.arm_length_m);
      if (thrust / 4.0 + half_differential_N > v.MaxThrustPerRotorN() ||
          thrust / 4.0 - half_differential_N < v.MinThrustPerRotorN()) {
        continue;  // saturated: the mixers differ by design
      }
      ++inside;
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(clip[i], first[i]) << thrust << ", " << moment << ", " << i;
    }
  }
  EXPECT_GT(inside, 100);  // the grid does reach inside the limits
}

TEST(MixerTest, PositiveMomentSpinsTheNoseRotorsFaster) {
  const VehicleParams v;
  for (const MixerKind mixer : kBothMixers) {
    const RotorSpeeds omega = MixToRotorSpeeds(mixer, v, {2.3, 0.05});
    EXPECT_GT(omega[2], omega[0]);
    EXPECT_GT(omega[3], omega[1]);
  }
}

TEST(MixerTest, HoverCommandGivesHoverSpeed) {
  const VehicleParams v;
  const double hover = std::sqrt(v.mass_kg * v.gravity_mps2 / 4.0 / v.thrust_coefficient_Ns2);
  for (const MixerKind mixer : kBothMixers) {
    for (const double w : MixToRotorSpeeds(mixer, v, {v.mass_kg * v.gravity_mps2, 0.0})) EXPECT_NEAR(w, hover, 1e-12);
  }
}

// 0.95 N per rotor and 0.1 N differential: the nose pair would need 1.05 N > F_max = 1.0385 N.
ThrustMoment TopSaturating(const VehicleParams& v) { return {3.8, 0.1 * 4.0 * v.arm_length_m}; }
// 0.1 N per rotor with a 0.1 N nose-down differential: the nose pair would go below F_min.
ThrustMoment BottomSaturating(const VehicleParams& v) { return {0.4, -0.1 * 4.0 * v.arm_length_m}; }

TEST(MixerTest, MomentFirstSaturationAtTheTopKeepsTheMomentAndLowersTheCollective) {
  const VehicleParams v;
  const double f_max = 1.8 * v.mass_kg * v.gravity_mps2 / 4.0;  // 1.0385 N
  const ThrustMoment c = TopSaturating(v);
  const Produced p = Produce(v, MixToRotorSpeeds(kMomentFirst, v, c));
  EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance);  // attitude first
  EXPECT_NEAR(p.f[2], f_max, kForceTolerance);               // the nose pair at its limit
  EXPECT_NEAR(p.f[0], f_max - 0.2, kForceTolerance);
  EXPECT_NEAR(p.thrust_N, 4.0 * (f_max - 0.1), kForceTolerance);  // less than asked
  EXPECT_LT(p.thrust_N, c.thrust_N);
}

// The paper's mixer: the nose pair is clipped to F_max, the tail pair keeps its own command, so
// both the moment and the thrust fall short by the clipped part.
TEST(MixerTest, PerRotorClipSaturationAtTheTopClipsOnlyTheSaturatedPair) {
  const VehicleParams v;
  const double f_max = 1.8 * v.mass_kg * v.gravity_mps2 / 4.0;
  const ThrustMoment c = TopSaturating(v);
  const Produced p = Produce(v, MixToRotorSpeeds(kPerRotorClip, v, c));
  EXPECT_NEAR(p.f[2], f_max, kForceTolerance);
  EXPECT_NEAR(p.f[0], 0.95 - 0.1, kForceTolerance);  // the tail pair as commanded
  EXPECT_NEAR(p.moment_Nm, 2.0 * (f_max - 0.85) * v.arm_length_m, kMomentTolerance);
  EXPECT_NEAR(p.thrust_N, 2.0 * (f_max + 0.85), kForceTolerance);
}

TEST(MixerTest, MomentFirstSaturationAtTheBottomKeepsTheMomentAndRaisesTheCollective) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  const double f_min = 0.1 * v.mass_kg * v.gravity_mps2 / 4.0;
  const ThrustMoment c = BottomSaturating(v);
  const Produced p = Produce(v, MixToRotorSpeeds(kMomentFirst, v, c));
  EXPECT_NEAR(p.moment_Nm, c.moment_Nm, kMomentTolerance);
  EXPECT_NEAR(p.f[2], f_min, kForceTolerance);
  EXPECT_NEAR(p.f[0], f_min + 0.2, kForceTolerance);
  EXPECT_GT(p.thrust_N, c.thrust_N);
}

TEST(MixerTest, PerRotorClipSaturationAtTheBottomClipsOnlyTheSaturatedPair) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  const double f_min = 0.1 * v.mass_kg * v.gravity_mps2 / 4.0;  // 0.0577 N
  const Produced p = Produce(v, MixToRotorSpeeds(kPerRotorClip, v, BottomSaturating(v)));
  EXPECT_NEAR(p.f[2], f_min, kForceTolerance);      // asked 0.0 N
  EXPECT_NEAR(p.f[0], 0.2, kForceTolerance);        // the tail pair as commanded
  EXPECT_NEAR(p.moment_Nm, 2.0 * (f_min - 0.2) * v.arm_length_m, kMomentTolerance);
}

TEST(MixerTest, ZeroOrNegativeThrustStopsTheRotors) {
  const VehicleParams v;  // F_min = 0
  for (const MixerKind mixer : kBothMixers) {
    for (const double thrust : {0.0, -1.0}) {
      for (const double w : MixToRotorSpeeds(mixer, v, {thrust, 0.0})) EXPECT_EQ(w, 0.0);
    }
  }
}

// At a thrust near hover, a moment beyond the rotor range puts one pair at F_max and the other at
// F_min with either mixer: the largest moment available.
TEST(MixerTest, ImpossibleMomentIsClippedToTheLargestAvailable) {
  VehicleParams v;
  v.min_thrust_ratio = 0.2;
  const double hover_N = v.mass_kg * v.gravity_mps2 / 4.0;
  const double f_max = 1.8 * hover_N, f_min = 0.2 * hover_N;
  const double largest_Nm = 2.0 * (f_max - f_min) * v.arm_length_m;
  for (const MixerKind mixer : kBothMixers) {
    for (const double sign : {1.0, -1.0}) {
      const Produced p = Produce(v, MixToRotorSpeeds(mixer, v, {2.3, sign * 10.0}));
      EXPECT_NEAR(p.moment_Nm, sign * largest_Nm, kMomentTolerance) << ToString(mixer) << sign;
      EXPECT_NEAR(p.f[sign > 0 ? 2 : 0], f_max, kForceTolerance);
      EXPECT_NEAR(p.f[sign > 0 ? 0 : 2], f_min, kForceTolerance);
    }
  }
}

TEST(MixerTest, SpeedsNeverLeaveTheMotorLimits) {
  VehicleParams v;
  v.min_thrust_ratio = 0.05;
  for (const MixerKind mixer : kBothMixers) {
    for (double thrust = -2.0; thrust <= 8.0; thrust += 0.37) {
      for (double moment = -0.5; moment <= 0.5; moment += 0.031) {
        for (const double w : MixToRotorSpeeds(mixer, v, {thrust, moment})) {
          // 1e-12 rad/s: sqrt of a clamped value against sqrt of the limit.
          EXPECT_LE(w, v.MaxRotorSpeed() + 1e-12);
          EXPECT_GE(w, v.MinRotorSpeed() - 1e-12);
        }
      }
    }
  }
}

// Central differences of MixToRotorSpeeds in thrust and in moment, rotor by rotor.
struct Differences {
  double by_thrust[4], by_moment[4];
};
Differences CentralDifferences(MixerKind mixer, const VehicleParams& v, const ThrustMoment& c) {
  // Steps of ~1e-6 N and 1e-7 N m: far below any clamp distance the commands below keep, large
  // enough that the rounding of omega (~1e-14 of ~2000 rad/s) stays out of the quotient.
  const double dT = 1e-6, dM = 1e-7;
  const RotorSpeeds t_up = MixToRotorSpeeds(mixer, v, {c.thrust_N + dT, c.moment_Nm});
  const RotorSpeeds t_down = MixToRotorSpeeds(mixer, v, {c.thrust_N - dT, c.moment_Nm});
  const RotorSpeeds m_up = MixToRotorSpeeds(mixer, v, {c.thrust_N, c.moment_Nm + dM});
  const RotorSpeeds m_down = MixToRotorSpeeds(mixer, v, {c.thrust_N, c.moment_Nm - dM});
  Differences d{};
  for (std::size_t i = 0; i < 4; ++i) {
    d.by_thrust[i] = (t_up[i] - t_down[i]) / (2.0 * dT);
    d.by_moment[i] = (m_up[i] - m_down[i]) / (2.0 * dM);
  }
  return d;
}

void ExpectDerivativeMatchesDifferences(MixerKind mixer, const VehicleParams& v, const ThrustMoment& c) {
  SCOPED_TRACE(std::string(ToString(mixer)) + ": T = " + std::to_string(c.thrust_N) + " N, M = " +
               std::to_string(c.moment_Nm) + " N m");
  const MixerDerivative d = DifferentiateMix(mixer, v, c);
  const Differences numeric = CentralDifferences(mixer, v, c);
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
  for (const MixerKind mixer : kBothMixers) {
    for (const ThrustMoment& c : {ThrustMoment{2.3, 0.0}, ThrustMoment{3.8, 0.03}, ThrustMoment{0.4, -0.03},
                                  ThrustMoment{2.3, 10.0}, ThrustMoment{-1.0, 0.0}}) {
      const RotorSpeeds mixed = MixToRotorSpeeds(mixer, v, c);
      const MixerDerivative d = DifferentiateMix(mixer, v, c);
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.speeds[i], mixed[i]) << i;
    }
  }
}

TEST(MixerTest, DerivativeMatchesCentralDifferencesWithinTheLimits) {
  const VehicleParams v;
  for (const MixerKind mixer : kBothMixers) {
    for (const ThrustMoment& c : {ThrustMoment{2.3077, 0.0}, ThrustMoment{2.5, 0.05}, ThrustMoment{1.9, -0.04},
                                  ThrustMoment{3.0, 0.06}}) {
      ExpectDerivativeMatchesDifferences(mixer, v, c);
      const MixerDerivative d = DifferentiateMix(mixer, v, c);
      // Unsaturated: dF_i/dT = 1/4 for all, dF_i/dM = -+1/(4L) on tail and nose.
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.dforce_dthrust_per_N[i], 0.25) << i;
      EXPECT_EQ(d.dforce_dmoment_per_m[0], -1.0 / (4.0 * v.arm_length_m));
      EXPECT_EQ(d.dforce_dmoment_per_m[3], 1.0 / (4.0 * v.arm_length_m));
    }
  }
}

// Moment first, the collective shifted down (the nose pair at F_max) or up (the nose pair at
// F_min): the thrust no longer moves the rotors, and the moment moves only the pair that is not at
// its limit, by twice the free pair's share.
TEST(MixerTest, MomentFirstDerivativeOnTheShiftedCollectiveBranches) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  for (const ThrustMoment& c : {TopSaturating(v), BottomSaturating(v)}) {
    ExpectDerivativeMatchesDifferences(kMomentFirst, v, c);
    const MixerDerivative d = DifferentiateMix(kMomentFirst, v, c);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.dforce_dthrust_per_N[i], 0.0) << i;
    EXPECT_EQ(d.SpeedByMoment(2), 0.0);  // the nose pair stays at its limit
    EXPECT_EQ(d.dforce_dmoment_per_m[0], -2.0 / (4.0 * v.arm_length_m));
  }
}

// Per-rotor clip with the nose pair clipped: it moves with neither input; the tail pair moves
// with both as if nothing were clipped.
TEST(MixerTest, PerRotorClipDerivativeOnAClippedPair) {
  VehicleParams v;
  v.min_thrust_ratio = 0.1;
  for (const ThrustMoment& c : {TopSaturating(v), BottomSaturating(v)}) {
    ExpectDerivativeMatchesDifferences(kPerRotorClip, v, c);
    const MixerDerivative d = DifferentiateMix(kPerRotorClip, v, c);
    for (std::size_t nose = 2; nose < 4; ++nose) {
      EXPECT_EQ(d.dforce_dthrust_per_N[nose], 0.0);
      EXPECT_EQ(d.dforce_dmoment_per_m[nose], 0.0);
    }
    for (std::size_t tail = 0; tail < 2; ++tail) {
      EXPECT_EQ(d.dforce_dthrust_per_N[tail], 0.25);
      EXPECT_EQ(d.dforce_dmoment_per_m[tail], -1.0 / (4.0 * v.arm_length_m));
    }
  }
}

// A moment beyond the rotor range at a thrust near hover: both pairs are at a limit with either
// mixer (moment first: differential and collective clamped), so nothing moves.
TEST(MixerTest, DerivativeOfAnImpossibleMomentIsZero) {
  VehicleParams v;
  v.min_thrust_ratio = 0.2;
  for (const MixerKind mixer : kBothMixers) {
    for (const double sign : {1.0, -1.0}) {
      const ThrustMoment c{2.3, sign * 10.0};
      ExpectDerivativeMatchesDifferences(mixer, v, c);
      const MixerDerivative d = DifferentiateMix(mixer, v, c);
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(d.SpeedByThrust(i), 0.0) << i;
        EXPECT_EQ(d.SpeedByMoment(i), 0.0) << i;
      }
    }
  }
}

// A rotor commanded to no thrust (F_min = 0): the square root's derivative is infinite at zero,
// the branch taken (a stopped rotor, omega = sqrt(max(F, 0) / C_F)) gives zero instead.
TEST(MixerTest, DerivativeOfAStoppedRotorIsZero) {
  const VehicleParams v;  // F_min = 0
  for (const MixerKind mixer : kBothMixers) {
    for (const double thrust : {0.0, -1.0}) {
      const MixerDerivative d = DifferentiateMix(mixer, v, {thrust, 0.0});
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(d.dspeed_dforce_radps_per_N[i], 0.0) << i;
        EXPECT_EQ(d.SpeedByThrust(i), 0.0) << i;
      }
    }
    // Just above zero the derivative is 1 / (2 C_F omega), large but finite.
    ExpectDerivativeMatchesDifferences(mixer, v, {0.4, 0.0});
  }
}

}  // namespace
}  // namespace perch
