// Tests for controllers/gtc.h: on the reference with zero error the command is exactly the
// feedforward (thrust m g, moment I thetaddot_d plus the lag lead I thetadddot_d / k_m), each
// feedback term moves the command by its gain times the error, the two pitch-command sources, the
// options as read from a study, and the nominal closed loop landing on the plan.
#include "controllers/gtc.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"
#include "engine/simulator.h"
#include "engine/study_reader.h"
#include "tests/controllers/reference_fixtures.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

constexpr double kHalfPi = std::numbers::pi / 2.0;

// The cubic profile's derivatives, written out again: theta = pi/2 (3 s^2 - 2 s^3), s = t / T.
double CubicPitchAccel(double t, double T) { return kHalfPi * (6.0 - 12.0 * t / T) / (T * T); }
double CubicPitchJerk(double T) { return -12.0 * kHalfPi / (T * T * T); }

// Builds a controller of `type` from YAML option text, as a study would.
std::unique_ptr<Controller> Make(const std::string& type, const std::string& options_yaml, const VehicleParams& v) {
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap options(ParseYaml("type: " + type + "\n" + options_yaml, "options.yaml"), "controllers[0]",
                    std::make_shared<const std::string>("options.yaml"), resolved);
  std::string read_type;
  options.Read("type", &read_type);
  return MakeController(type, ControllerContext{v}, options);
}

TEST(GtcTest, OnTheReferenceTheCommandIsTheFeedforward) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const double T = plan.duration_s();
  const GtcController gtc(GtcOptions{}, v);
  for (int k = 0; k <= 20; ++k) {
    const double t = T * k / 20.0;
    const ControlOutput out = gtc.Compute(t, OnReference(plan.AtTime(t)), plan);
    // f_des = m (g e_z + a_d) = m g (-sin theta_d, cos theta_d) = m g b3, so F = m g exactly; 1e-12 N
    // is rounding of the projection.
    EXPECT_NEAR(out.command.thrust_N, v.mass_kg * v.gravity_mps2, 1e-12) << "t = " << t;
    // M = I thetaddot_d + I thetadddot_d / k_m (lag_compensation on by default); 1e-12 N m on
    // ~0.1 N m.
    const double expected = v.inertia_kgm2 * CubicPitchAccel(t, T) + v.inertia_kgm2 * CubicPitchJerk(T) / v.motor_gain_per_s;
    EXPECT_NEAR(out.command.moment_Nm, expected, 1e-12) << "t = " << t;
    EXPECT_EQ(out.pitch_command_rad, plan.AtTime(t).pitch_rad);
    EXPECT_EQ(out.reference.time_s, t);  // indexed by time
  }
}

TEST(GtcTest, FeedforwardSwitches) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const double T = plan.duration_s();
  const double t = 0.3 * T;
  const State s = OnReference(plan.AtTime(t));
  const double theta = plan.AtTime(t).pitch_rad;

  GtcOptions no_lag;
  no_lag.lag_compensation = false;
  EXPECT_NEAR(GtcController(no_lag, v).Compute(t, s, plan).command.moment_Nm, v.inertia_kgm2 * CubicPitchAccel(t, T),
              1e-12);

  GtcOptions no_pitch_ff = no_lag;
  no_pitch_ff.pitch_accel_feedforward = false;
  EXPECT_EQ(GtcController(no_pitch_ff, v).Compute(t, s, plan).command.moment_Nm, 0.0);

  // Without m a_d, f_des = m g e_z and F = m g cos(theta).
  GtcOptions no_accel_ff;
  no_accel_ff.acceleration_feedforward = false;
  EXPECT_NEAR(GtcController(no_accel_ff, v).Compute(t, s, plan).command.thrust_N,
              v.mass_kg * v.gravity_mps2 * std::cos(theta), 1e-12);
}

// Regression (engine/core/plan.cc): outside [0, T_est] the reference used to carry the profile's end
// values of thetaddot and thetadddot (+-58 rad/s^2, -291 rad/s^3), so GTC kept commanding a
// nose-down moment of ~0.15 N m after T_est while holding pi/2 was planned.
TEST(GtcTest, NoMomentOnTheHeldReferenceOutsideThePlan) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const GtcController gtc(GtcOptions{}, v);
  for (const double t : {-0.05, plan.duration_s() + 1e-9, plan.duration_s() + 0.05}) {
    const ControlOutput out = gtc.Compute(t, OnReference(plan.AtTime(t)), plan);
    EXPECT_EQ(out.command.moment_Nm, 0.0) << "t = " << t;
    // m g along b3 (the held contact attitude has zero planned acceleration, so f_des = m g e_z
    // and F = m g cos theta: 0 at pi/2, m g at 0).
    EXPECT_NEAR(out.command.thrust_N, v.mass_kg * v.gravity_mps2 * std::cos(out.reference.pitch_rad), 1e-12);
  }
}

TEST(GtcTest, EachFeedbackTermActsWithItsGain) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const GtcOptions o;
  const GtcController gtc(o, v);
  const double t = 0.25;
  const ReferencePoint r = plan.AtTime(t);
  const State on = OnReference(r);
  const ControlOutput base = gtc.Compute(t, on, plan);
  const double c = std::cos(r.pitch_rad), s = std::sin(r.pitch_rad);

  // Below the reference: more thrust, by k_p * 1 cm projected on b3 = (-sin, cos).
  State low = on;
  low[kZ] -= 0.01;
  const double low_thrust = gtc.Compute(t, low, plan).command.thrust_N;
  EXPECT_GT(low_thrust, base.command.thrust_N);
  // 1e-12 N: the same sums in another order.
  EXPECT_NEAR(low_thrust - base.command.thrust_N, o.position_gain_Npm * 0.01 * c, 1e-12);

  // Behind the reference (x smaller): the x force pushes towards the wall, and b3's x component is
  // -sin theta, so the thrust falls by k_p * 1 cm * sin theta.
  State behind = on;
  behind[kX] -= 0.01;
  EXPECT_NEAR(gtc.Compute(t, behind, plan).command.thrust_N - base.command.thrust_N, -o.position_gain_Npm * 0.01 * s,
              1e-12);

  // Sinking too fast: more thrust by k_v * 0.1 m/s projected.
  State sinking = on;
  sinking[kW] -= 0.1;
  EXPECT_NEAR(gtc.Compute(t, sinking, plan).command.thrust_N - base.command.thrust_N, o.velocity_gain_Nspm * 0.1 * c,
              1e-12);

  // Pitched up too far, or pitching up too fast: a nose-down correction.
  State pitched = on;
  pitched[kPitch] += 0.02;
  EXPECT_NEAR(gtc.Compute(t, pitched, plan).command.moment_Nm - base.command.moment_Nm, -o.pitch_gain_Nmprad * 0.02,
              1e-12);
  State rate = on;
  rate[kQ] += 0.5;
  EXPECT_NEAR(gtc.Compute(t, rate, plan).command.moment_Nm - base.command.moment_Nm,
              -o.pitch_rate_gain_Nmsprad * 0.5, 1e-12);
}

TEST(GtcTest, PitchCommandSources) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  GtcOptions along_thrust;
  along_thrust.pitch_command = PitchCommandSource::kThrustDirection;
  const GtcController lee(along_thrust, v);
  const GtcController planned(GtcOptions{}, v);

  // On the reference f_des = m g b3(theta_d): the thrust direction is the planned pitch.
  for (const double t : {0.0, 0.1, 0.2, 0.3}) {
    const State on = OnReference(plan.AtTime(t));
    EXPECT_NEAR(lee.Compute(t, on, plan).pitch_command_rad, plan.AtTime(t).pitch_rad, 1e-12) << t;
  }

  // 5 cm behind the start: f_des = (k_p 0.05, m g), so theta_c = atan2(-k_p 0.05, m g) < 0, a
  // nose-down tilt that pushes towards the wall; "planned" keeps theta_d = 0.
  State behind = OnReference(plan.AtTime(0.0));
  behind[kX] -= 0.05;
  const double kp = along_thrust.position_gain_Npm;
  EXPECT_NEAR(lee.Compute(0.0, behind, plan).pitch_command_rad, std::atan2(-kp * 0.05, v.mass_kg * v.gravity_mps2),
              1e-12);
  EXPECT_LT(lee.Compute(0.0, behind, plan).pitch_command_rad, 0.0);
  EXPECT_EQ(planned.Compute(0.0, behind, plan).pitch_command_rad, 0.0);
  // The moments differ by k_theta times the pitch-command difference.
  EXPECT_NEAR(lee.Compute(0.0, behind, plan).command.moment_Nm - planned.Compute(0.0, behind, plan).command.moment_Nm,
              along_thrust.pitch_gain_Nmprad * std::atan2(-kp * 0.05, v.mass_kg * v.gravity_mps2), 1e-12);
}

TEST(GtcTest, OptionsAreReadFromTheStudy) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const auto gtc = Make("gtc", "position_gain_Npm: 10\npitch_command: thrust_direction\nlag_compensation: false\n", v);
  const State on = OnReference(plan.AtTime(0.1));
  State low = on;
  low[kZ] -= 0.01;
  // k_p = 10 at t = 0.1 (theta_d = 0.29 rad): +10 * 0.01 * cos(theta_d).
  EXPECT_NEAR(gtc->Compute(0.1, low, plan).command.thrust_N - gtc->Compute(0.1, on, plan).command.thrust_N,
              0.1 * std::cos(plan.AtTime(0.1).pitch_rad), 1e-12);
  const double T = plan.duration_s();
  EXPECT_NEAR(gtc->Compute(0.1, on, plan).command.moment_Nm, v.inertia_kgm2 * CubicPitchAccel(0.1, T), 1e-12);
}

TEST(GtcTest, RejectsBadOptions) {
  const VehicleParams v;
  struct Bad { const char* yaml; const char* message; };
  const Bad cases[] = {
      {"velocity_gain_Nspm: -1\n", "options.yaml:2: controllers[0].velocity_gain_Nspm = -1. Violated constraint: "
                                   "velocity_gain_Nspm >= 0"},
      {"pitch_command: lee\n", "options.yaml:2: controllers[0].pitch_command = lee. Violated constraint: one of "
                               "thrust_direction, planned"},
      {"lag_compensation: 1\n", "options.yaml:2: controllers[0].lag_compensation = 1. Expected true or false"},
      {"k_p: 1\n", "options.yaml:2: unknown key controllers[0].k_p"},
  };
  for (const Bad& bad : cases) {
    try {
      Make("gtc", bad.yaml, v);
      ADD_FAILURE() << "accepted " << bad.yaml;
    } catch (const ConfigError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(bad.message));
    }
  }
}

TEST(GtcTest, PitchCommandSourceRoundTripsThroughText) {
  for (const PitchCommandSource s : {PitchCommandSource::kThrustDirection, PitchCommandSource::kPlanned}) {
    PitchCommandSource parsed = PitchCommandSource::kPlanned;
    ASSERT_TRUE(FromString(ToString(s), &parsed));
    EXPECT_EQ(parsed, s);
  }
}

// The nominal Case0 in closed loop lands on the planned contact state. The residual comes from what
// the feedforward leaves out: the plant starts with rotors at the plan's t = 0 speeds but the
// thrust ~ omega^2 lags its command (k_m = 20/s) in a way the first-order lead only approximately
// cancels. Observed (default solver): dt = -0.4 ms, dU = +0.009 m/s, W = -0.004 m/s,
// d(theta) = -0.0014 rad, z = -2.6 mm, q = 0.014 rad/s. The bounds are a few times that, and a
// tenth or less of the success envelope (0.2 m/s, 0.1 rad, 5 cm), so a degraded tracker fails.
void ExpectNominalContactOnPlan(const std::string& controller_name) {
  Study study;
  std::string error;
  ASSERT_TRUE(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study, &error)) << error;
  const int index = study.FindController(controller_name);
  ASSERT_GE(index, 0);
  Simulator simulator(study.simulation.solver);
  const Outcome o = simulator.Run(MakeClosedLoop(study, index, {}), MakeInitialState(study, {}), study.simulation.max_time_s);
  ASSERT_EQ(o.kind, OutcomeKind::kContact) << o.message;
  const ReferencePoint& planned = study.plan.contact();
  EXPECT_NEAR(o.time_s, study.plan.duration_s(), 0.002);     // s
  EXPECT_NEAR(o.state[kU], planned.u_mps, 0.03);             // m/s (planned 0.613)
  EXPECT_NEAR(o.state[kW], 0.0, 0.015);                      // m/s
  EXPECT_NEAR(o.state[kPitch], kHalfPi, 0.005);              // rad
  EXPECT_NEAR(o.state[kQ], 0.0, 0.05);                       // rad/s
  EXPECT_NEAR(o.state[kZ], study.plan_options.target_z_m, 0.008);  // m
}

TEST(GtcTest, NominalClosedLoopLandsOnThePlan) { ExpectNominalContactOnPlan("GTC"); }

}  // namespace
}  // namespace perch
