// Tests for engine/core/plan.h: the flight-time estimate against its closed form, the reference against
// an independent Gauss-Kronrod quadrature of the open-loop equations (the paper's section 3.2),
// the end conditions, the extensions outside [0, T_est], the inverse map t(x), and each rejected
// option with its message.
#include "engine/core/plan.h"
#include "tests/engine/core/paper_vehicle.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = kPi / 2.0;


Plan BuildOrDie(const PlanOptions& options, const VehicleParams& v = PaperVehicle()) {
  Plan plan;
  Status status;
  EXPECT_TRUE(IsOk(status = Plan::Build(v, options, &plan)));
  return plan;
}

// The beta_max and T_est of section 3.2 in closed form: both nose rotors at F_max = 1.8 m g / 4,
// both tail rotors off, arm L.
double BetaMax(const VehicleParams& v) { return 2.0 * 1.8 * (v.mass_kg * v.gravity_mps2 / 4.0) * v.arm_length_m / v.inertia_kgm2; }

// An independent open-loop reference: pitch profile written out again, and the velocities and
// positions by Gauss-Kronrod quadrature (positions through Cauchy's formula for a repeated
// integral, x(t) = x0 + U0 t + int_0^t (t - s) a(s) ds), with the initial state solved as in the
// paper's "Setting the initial states".
class IndependentReference {
 public:
  IndependentReference(double g, double duration_s, PitchProfile profile, double u0, double contact_x,
                       double target_z)
      : g_(g), T_(duration_s), profile_(profile), u0_(u0) {
    w0_ = -Integrate([&](double s) { return Az(s); }, T_);
    x0_ = contact_x - u0_ * T_ - Integrate([&](double s) { return (T_ - s) * Ax(s); }, T_);
    z0_ = target_z - w0_ * T_ - Integrate([&](double s) { return (T_ - s) * Az(s); }, T_);
  }

  double Pitch(double t) const {
    const double s = t / T_;
    if (profile_ == PitchProfile::kCubic) return kHalfPi * (3 * s * s - 2 * s * s * s);
    return kHalfPi * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
  }
  double Ax(double t) const { return -g_ * std::sin(Pitch(t)); }
  double Az(double t) const { return g_ * (std::cos(Pitch(t)) - 1.0); }
  double U(double t) const { return u0_ + Integrate([&](double s) { return Ax(s); }, t); }
  double W(double t) const { return w0_ + Integrate([&](double s) { return Az(s); }, t); }
  double X(double t) const { return x0_ + u0_ * t + Integrate([&](double s) { return (t - s) * Ax(s); }, t); }
  double Z(double t) const { return z0_ + w0_ * t + Integrate([&](double s) { return (t - s) * Az(s); }, t); }
  double w0() const { return w0_; }

 private:
  template <typename F>
  static double Integrate(F f, double upper) {
    if (upper <= 0.0) return 0.0;
    // The integrands are entire functions of s on an interval of 0.4 s: one 61-point Kronrod panel
    // is already at rounding level (~1e-16), and the adaptive refinement (error estimate 1e-13)
    // only confirms it.
    return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, upper, 8, 1e-13);
  }

  double g_, T_;
  PitchProfile profile_;
  double u0_, w0_ = 0, x0_ = 0, z0_ = 0;
};

TEST(PlanTest, FlightTimeEstimateMatchesClosedForm) {
  const Plan plan = BuildOrDie(PlanOptions{});
  const double beta = BetaMax(PaperVehicle());
  // The brief's numbers: beta_max = 77.885 rad/s^2, T_est = 0.4017 s (the paper rounds to 77.72
  // and 0.4 s).
  EXPECT_NEAR(beta, 77.885, 1e-3);
  // 1e-12 relative: the same closed form in another order of operations.
  EXPECT_NEAR(plan.max_pitch_accel_radps2(), beta, 1e-12 * beta);
  EXPECT_NEAR(plan.min_flight_time_s(), std::sqrt(kPi / beta), 1e-14);
  EXPECT_NEAR(plan.duration_s(), 2.0 * std::sqrt(kPi / beta), 1e-14);
  EXPECT_NEAR(plan.duration_s(), 0.4017, 1e-4);

  PlanOptions slower;
  slower.time_scale = 1.5;
  EXPECT_NEAR(BuildOrDie(slower).duration_s(), 1.5 * std::sqrt(kPi / beta), 1e-14);
}

TEST(PlanTest, MeetsTheContactConditionsAtTEst) {
  PlanOptions options;
  options.wall_x_m = 1.5;
  options.target_z_m = 2.0;
  options.mechanism_offset_m = 0.05;
  const Plan plan = BuildOrDie(options);
  const double T = plan.duration_s();
  const ReferencePoint end = plan.AtTime(T);
  // Tight: the initial state is solved so that these hold; only rounding of the tabulated sums
  // (~1e-16 per step over 2000 steps) remains.
  EXPECT_NEAR(end.x_m, 1.45, 1e-12);
  EXPECT_NEAR(end.z_m, 2.0, 1e-12);
  EXPECT_NEAR(end.w_mps, 0.0, 1e-12);
  EXPECT_EQ(end.pitch_rad, kHalfPi);
  EXPECT_NEAR(end.pitch_rate_radps, 0.0, 1e-12);
  EXPECT_NEAR(end.thrust_N, 0.235 * 9.82, 1e-15);
  // contact() is the same point.
  EXPECT_EQ(plan.contact().x_m, end.x_m);
  EXPECT_EQ(plan.contact().u_mps, end.u_mps);

  const ReferencePoint start = plan.AtTime(0.0);
  EXPECT_EQ(start.pitch_rad, 0.0);
  EXPECT_EQ(start.pitch_rate_radps, 0.0);
  EXPECT_EQ(start.u_mps, 3.0);  // the given U0
  EXPECT_EQ(start.ax_mps2, 0.0);
  EXPECT_EQ(start.az_mps2, 0.0);
  // W0 = -integral of g (cos theta - 1): positive, the reference sinks during the pitch-up.
  EXPECT_NEAR(start.w_mps, 1.56, 5e-3);
}

TEST(PlanTest, AgreesWithIndependentQuadrature) {
  for (const PitchProfile profile : {PitchProfile::kCubic, PitchProfile::kQuintic}) {
    PlanOptions options;
    options.pitch_profile = profile;
    options.wall_x_m = 0.4;
    options.target_z_m = -0.3;
    options.mechanism_offset_m = 0.02;
    const Plan plan = BuildOrDie(options);
    const double T = plan.duration_s();
    const IndependentReference truth(9.82, T, profile, 3.0, 0.38, -0.3);
    EXPECT_NEAR(plan.start().w_mps, truth.w0(), 1e-12) << ToString(profile);
    for (int k = 0; k <= 40; ++k) {
      // Off-node times too (2000 table intervals; 40 samples land between nodes).
      const double t = T * (k + (k < 40 && k % 3 == 1 ? 0.37 : 0.0)) / 40.0;
      const ReferencePoint r = plan.AtTime(t);
      const std::string where = ToString(profile) + " at t = " + std::to_string(t);
      // The plan integrates with RK4 and interpolates with cubic Hermite over 2000 intervals:
      // O(h^4) errors ~1e-14. 1e-11 in m and m/s leaves margin for rounding over the table,
      // and still catches any wrong factor or sign by ten orders of magnitude.
      EXPECT_NEAR(r.x_m, truth.X(t), 1e-11) << where;
      EXPECT_NEAR(r.z_m, truth.Z(t), 1e-11) << where;
      EXPECT_NEAR(r.u_mps, truth.U(t), 1e-11) << where;
      EXPECT_NEAR(r.w_mps, truth.W(t), 1e-11) << where;
      // Pitch and accelerations are closed forms: rounding only.
      EXPECT_NEAR(r.pitch_rad, truth.Pitch(t), 1e-14) << where;
      EXPECT_NEAR(r.ax_mps2, truth.Ax(t), 1e-13) << where;
      EXPECT_NEAR(r.az_mps2, truth.Az(t), 1e-13) << where;
    }
  }
}

TEST(PlanTest, PitchDerivativesMatchFiniteDifferences) {
  for (const PitchProfile profile : {PitchProfile::kCubic, PitchProfile::kQuintic}) {
    PlanOptions options;
    options.pitch_profile = profile;
    const Plan plan = BuildOrDie(options);
    const double T = plan.duration_s();
    const double h = 1e-5;
    for (const double t : {0.1 * T, 0.33 * T, 0.5 * T, 0.8 * T}) {
      const ReferencePoint lo = plan.AtTime(t - h), mid = plan.AtTime(t), hi = plan.AtTime(t + h);
      // Central differences with h = 1e-5 s: truncation error h^2/6 times the next derivative
      // (up to ~300 rad/s^3, ~2e4 rad/s^4 and ~1e5 rad/s^5 for the quintic), rounding ~1e-16 f / h.
      // Each bound is ~30x that estimate and far below any wrong-factor error.
      EXPECT_NEAR(mid.pitch_rate_radps, (hi.pitch_rad - lo.pitch_rad) / (2 * h), 1e-7) << ToString(profile);
      EXPECT_NEAR(mid.pitch_accel_radps2, (hi.pitch_rate_radps - lo.pitch_rate_radps) / (2 * h), 1e-5)
          << ToString(profile);
      EXPECT_NEAR(mid.pitch_jerk_radps3, (hi.pitch_accel_radps2 - lo.pitch_accel_radps2) / (2 * h), 1e-4)
          << ToString(profile);
    }
  }
}

TEST(PlanTest, CubicPitchAccelerationClosedForm) {
  const Plan plan = BuildOrDie(PlanOptions{});
  const double T = plan.duration_s();
  // theta'' = pi/2 * 6 / T^2 at s = 0 and its negative at s = 1; jerk -12 pi/2 / T^3 throughout.
  // Rounding only: 1e-12 on ~58 rad/s^2, 1e-10 on ~290 rad/s^3 (T^3 amplifies the rounding of T).
  EXPECT_NEAR(plan.AtTime(0.0).pitch_accel_radps2, 3.0 * kPi / (T * T), 1e-12);
  EXPECT_NEAR(plan.AtTime(T).pitch_accel_radps2, -3.0 * kPi / (T * T), 1e-12);
  EXPECT_NEAR(plan.AtTime(0.3 * T).pitch_jerk_radps3, -6.0 * kPi / (T * T * T), 1e-10);
}

TEST(PlanTest, QuinticProfileMeetsTheEndConditions) {
  PlanOptions options;
  options.pitch_profile = PitchProfile::kQuintic;
  options.target_z_m = 0.25;
  const Plan plan = BuildOrDie(options);
  const ReferencePoint end = plan.AtTime(plan.duration_s());
  // As for the cubic: solved for, rounding only.
  EXPECT_NEAR(end.x_m, 0.0, 1e-12);
  EXPECT_NEAR(end.z_m, 0.25, 1e-12);
  EXPECT_NEAR(end.w_mps, 0.0, 1e-12);
  EXPECT_NEAR(end.pitch_rad, kHalfPi, 1e-15);
  EXPECT_NEAR(end.pitch_rate_radps, 0.0, 1e-12);
  // Quintic: zero acceleration at both ends (60 - 180 + 120 = 0; 1e-9 covers any rounding of
  // terms of ~1e4 rad/s^2).
  EXPECT_NEAR(end.pitch_accel_radps2, 0.0, 1e-9);
  const ReferencePoint start = plan.AtTime(0.0);
  EXPECT_EQ(start.pitch_rad, 0.0);
  EXPECT_EQ(start.pitch_rate_radps, 0.0);
  EXPECT_EQ(start.pitch_accel_radps2, 0.0);
}

TEST(PlanTest, ContactSpeedSpecificationGivesThatContactSpeed) {
  PlanOptions options;
  options.speed_specification = SpeedSpecification::kContactSpeed;
  options.contact_speed_mps = 0.8;
  options.initial_speed_mps = 12.0;  // ignored under this specification (but within bounds)
  const Plan plan = BuildOrDie(options);
  // 1e-12 m/s: U0 = U_c - delta_U, and contact U = U0 + delta_U, so only rounding remains.
  EXPECT_NEAR(plan.contact().u_mps, 0.8, 1e-12);
  EXPECT_NEAR(plan.AtTime(plan.duration_s()).u_mps, 0.8, 1e-12);
  // U0 against the independent quadrature of delta_U = int -g sin theta.
  const IndependentReference truth(9.82, plan.duration_s(), PitchProfile::kCubic, 0.0, 0.0, 0.0);
  EXPECT_NEAR(plan.start().u_mps, 0.8 - truth.U(plan.duration_s()), 1e-11);
  EXPECT_NEAR(plan.contact().x_m, 0.0, 1e-12);
}

TEST(PlanTest, AtPositionInvertsAtTime) {
  PlanOptions options;
  options.wall_x_m = 0.7;
  options.mechanism_offset_m = 0.03;
  const Plan plan = BuildOrDie(options);
  const double T = plan.duration_s();
  for (int k = 0; k <= 97; ++k) {
    const double t = T * k / 97.0;
    const ReferencePoint by_time = plan.AtTime(t);
    const ReferencePoint by_position = plan.AtPosition(by_time.x_m);
    // The inverse table is cubic Hermite in x with exact slopes 1/U over 2000 intervals, its nodes
    // found by Newton on the forward table: ~4e-11 s at worst (measured). 1e-9 in s, m, m/s and
    // rad leaves a factor 25 and is far below the 1e-3 a wrong slope or node would give.
    EXPECT_NEAR(by_position.time_s, t, 1e-9) << "t = " << t;
    EXPECT_NEAR(plan.TimeAtPosition(by_time.x_m), t, 1e-9);
    EXPECT_NEAR(by_position.x_m, by_time.x_m, 1e-9);
    EXPECT_NEAR(by_position.z_m, by_time.z_m, 1e-9);
    EXPECT_NEAR(by_position.u_mps, by_time.u_mps, 1e-9);
    EXPECT_NEAR(by_position.w_mps, by_time.w_mps, 1e-9);
    EXPECT_NEAR(by_position.pitch_rad, by_time.pitch_rad, 1e-9);
    EXPECT_NEAR(by_position.pitch_rate_radps, by_time.pitch_rate_radps, 1e-8);  // ~30x larger values
  }
}

TEST(PlanTest, BeforeTheStartIsLevelFlightAtTheInitialVelocity) {
  const Plan plan = BuildOrDie(PlanOptions{});
  const ReferencePoint start = plan.start();
  for (const double t : {-0.5, -0.1, -1e-6}) {
    const ReferencePoint r = plan.AtTime(t);
    EXPECT_EQ(r.time_s, t);
    EXPECT_EQ(r.pitch_rad, 0.0);
    EXPECT_EQ(r.pitch_rate_radps, 0.0);
    EXPECT_EQ(r.pitch_accel_radps2, 0.0);
    EXPECT_EQ(r.pitch_jerk_radps3, 0.0);
    EXPECT_EQ(r.ax_mps2, 0.0);
    EXPECT_EQ(r.az_mps2, 0.0);
    EXPECT_EQ(r.u_mps, start.u_mps);
    EXPECT_EQ(r.w_mps, start.w_mps);
    // 1e-15 m: one product and one sum.
    EXPECT_NEAR(r.x_m, start.x_m + start.u_mps * t, 1e-15);
    EXPECT_NEAR(r.z_m, start.z_m + start.w_mps * t, 1e-15);
    // By position: x before the start maps to the same negative time.
    EXPECT_NEAR(plan.TimeAtPosition(r.x_m), t, 1e-15);
  }
}

TEST(PlanTest, AfterTheEndHoldsTheContactAttitudeAndVelocity) {
  PlanOptions options;
  options.mechanism_offset_m = 0.04;
  const Plan plan = BuildOrDie(options);
  const double T = plan.duration_s();
  const ReferencePoint contact = plan.contact();
  for (const double dt : {1e-6, 0.05, 0.3}) {
    const ReferencePoint r = plan.AtTime(T + dt);
    EXPECT_EQ(r.pitch_rad, kHalfPi);
    EXPECT_EQ(r.pitch_rate_radps, 0.0);
    EXPECT_EQ(r.pitch_accel_radps2, 0.0);
    EXPECT_EQ(r.pitch_jerk_radps3, 0.0);
    EXPECT_EQ(r.ax_mps2, 0.0);
    EXPECT_EQ(r.az_mps2, 0.0);
    EXPECT_EQ(r.u_mps, contact.u_mps);
    EXPECT_EQ(r.w_mps, contact.w_mps);
    EXPECT_NEAR(r.x_m, contact.x_m + contact.u_mps * dt, 1e-15);
  }
  // The wall itself (x = wall, beyond the contact point by the pad offset) maps past T_est.
  const double t_wall = plan.TimeAtPosition(0.0);
  EXPECT_NEAR(t_wall, T + 0.04 / contact.u_mps, 1e-12);
  EXPECT_GT(t_wall, T);
  EXPECT_NEAR(plan.AtPosition(0.1).time_s, T + 0.14 / contact.u_mps, 1e-12);
}

TEST(PlanTest, InitialStateIsThePlannedStartWithRotorsAtHover) {
  const VehicleParams v = PaperVehicle();
  const Plan plan = BuildOrDie(PlanOptions{});
  const State s = plan.InitialState(v);
  EXPECT_EQ(s[kX], plan.start().x_m);
  EXPECT_EQ(s[kZ], plan.start().z_m);
  EXPECT_EQ(s[kU], 3.0);
  EXPECT_EQ(s[kW], plan.start().w_mps);
  EXPECT_EQ(s[kPitch], 0.0);
  EXPECT_EQ(s[kQ], 0.0);
  const double hover = std::sqrt(0.235 * 9.82 / 4.0 / 0.0015);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(s[kRotor1 + i], hover, 1e-12);
}

TEST(PlanTest, RejectsTimeScaleBelowOne) {
  PlanOptions options;
  options.time_scale = 0.5;
  Plan plan;
  Status status;
  EXPECT_FALSE(IsOk(status = Plan::Build(PaperVehicle(), options, &plan)));
  EXPECT_THAT(status.message, HasSubstr("plan.time_scale = 0.5. Violated constraint: 1 <= time_scale <= 100"));
}

TEST(PlanTest, RejectsAnInitialSpeedThatNeverReachesTheWall) {
  // U0 = 1 m/s but the pitch-up removes delta_U ~ 2.39 m/s: the contact speed would be negative.
  PlanOptions options;
  options.initial_speed_mps = 1.0;
  Plan plan;
  Status status;
  EXPECT_FALSE(IsOk(status = Plan::Build(PaperVehicle(), options, &plan)));
  EXPECT_THAT(status.message, HasSubstr("planned contact speed would be -1.38"));
  EXPECT_THAT(status.message, HasSubstr("Violated constraint: contact speed > 0"));
}

TEST(PlanTest, RejectsNonPositiveContactSpeed) {
  PlanOptions options;
  options.speed_specification = SpeedSpecification::kContactSpeed;
  options.contact_speed_mps = -0.1;
  Plan plan;
  Status status;
  EXPECT_FALSE(IsOk(status = Plan::Build(PaperVehicle(), options, &plan)));
  EXPECT_THAT(status.message, HasSubstr("plan.contact_speed_mps = -0.1. Violated constraint: contact_speed_mps > 0"));
}

TEST(PlanTest, RejectsOtherBadOptions) {
  struct BadCase { PlanOptions options; const char* message; };
  PlanOptions zero_speed;
  zero_speed.initial_speed_mps = 0.0;
  PlanOptions offset;
  offset.mechanism_offset_m = -0.01;
  PlanOptions intervals;
  intervals.table_intervals = 8;
  PlanOptions wall;
  wall.wall_x_m = std::numeric_limits<double>::infinity();
  // Issue 14: past a micro quadrotor's physical bounds the plan's contacts were nonsense.
  PlanOptions far_wall;
  far_wall.wall_x_m = 1e300;
  PlanOptions high_target;
  high_target.target_z_m = -100.5;
  PlanOptions fast;
  fast.initial_speed_mps = 1e300;
  PlanOptions fast_contact;
  fast_contact.speed_specification = SpeedSpecification::kContactSpeed;
  fast_contact.contact_speed_mps = 51;
  PlanOptions long_plan;
  long_plan.time_scale = 150;
  PlanOptions long_arm;
  long_arm.mechanism_offset_m = 2;
  const BadCase cases[] = {
      {far_wall, "plan.wall_x_m = 1e+300. Violated constraint: -100 <= wall_x_m <= 100"},
      {high_target, "plan.target_z_m = -100.5. Violated constraint: -100 <= target_z_m <= 100"},
      {fast, "plan.initial_speed_mps = 1e+300. Violated constraint: initial_speed_mps <= 50"},
      {fast_contact, "plan.contact_speed_mps = 51. Violated constraint: contact_speed_mps <= 50"},
      {long_plan, "plan.time_scale = 150. Violated constraint: 1 <= time_scale <= 100"},
      {long_arm, "plan.mechanism_offset_m = 2. Violated constraint: 0 <= mechanism_offset_m <= 1"},
      {zero_speed, "plan.initial_speed_mps = 0. Violated constraint: initial_speed_mps > 0"},
      {offset, "plan.mechanism_offset_m = -0.01. Violated constraint: 0 <= mechanism_offset_m <= 1"},
      {intervals, "plan.table_intervals = 8. Violated constraint: 16 <= table_intervals <= 1000000"},
      {wall, "plan.wall_x_m = inf. Violated constraint: finite"},
  };
  for (const BadCase& c : cases) {
    Plan plan;
    Status status;
    EXPECT_FALSE(IsOk(status = Plan::Build(PaperVehicle(), c.options, &plan)));
    EXPECT_THAT(status.message, HasSubstr(c.message));
  }
}

TEST(PlanTest, RejectsAnInvalidVehicle) {
  VehicleParams v = PaperVehicle();
  v.inertia_kgm2 = 0.0;
  Plan plan;
  Status status;
  EXPECT_FALSE(IsOk(status = Plan::Build(v, PlanOptions{}, &plan)));
  EXPECT_THAT(status.message, HasSubstr("vehicle.inertia_kgm2 = 0. Violated constraint: inertia_kgm2 > 0"));
}

TEST(PlanTest, EnumsRoundTripThroughText) {
  for (const PitchProfile p : {PitchProfile::kCubic, PitchProfile::kQuintic}) {
    PitchProfile parsed = PitchProfile::kCubic;
    ASSERT_TRUE(FromString(ToString(p), &parsed));
    EXPECT_EQ(parsed, p);
  }
  for (const SpeedSpecification s : {SpeedSpecification::kInitialSpeed, SpeedSpecification::kContactSpeed}) {
    SpeedSpecification parsed = SpeedSpecification::kInitialSpeed;
    ASSERT_TRUE(FromString(ToString(s), &parsed));
    EXPECT_EQ(parsed, s);
  }
  PitchProfile untouched = PitchProfile::kQuintic;
  EXPECT_FALSE(FromString("spline", &untouched));
  EXPECT_EQ(untouched, PitchProfile::kQuintic);
  EXPECT_EQ(ToString(PitchProfile::kCubic), "cubic");
  EXPECT_EQ(ToString(SpeedSpecification::kContactSpeed), "contact_speed");
}

}  // namespace
}  // namespace perch
