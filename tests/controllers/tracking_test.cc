// Tests for controllers/tracking.h, the one law behind the types "gtc" (reference by time) and
// "mod" (reference by position). By time: on the reference with zero error the command is exactly
// the feedforward (thrust m g, moment I thetaddot_d plus the lag lead I thetadddot_d / k_m), each
// feedback term moves the command by its gain times the error, and the two pitch-command sources.
// By position: the reference is the plan at the vehicle's x (so time does not enter), the command
// is the time-indexed law's at the plan's time for that x, and a vehicle ahead of schedule is
// steered by a point further along the plan. Both types read the same options with the same
// messages, and in closed loop the nominal case lands on the plan under both, while the paper's
// Case1 (20 cm/s too fast) lands slower by position, as the paper's Table 3 reports.
#include "controllers/tracking.h"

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
#include "engine/study/study_reader.h"
#include "tests/controllers/reference_fixtures.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

constexpr double kHalfPi = std::numbers::pi / 2.0;

// The cubic profile's derivatives, written out again: theta = pi/2 (3 s^2 - 2 s^3), s = t / T.
double CubicPitchAccel(double t, double T) { return kHalfPi * (6.0 - 12.0 * t / T) / (T * T); }
double CubicPitchJerk(double T) { return -12.0 * kHalfPi / (T * T * T); }

TrackingController ByTime(const TrackingOptions& o, const VehicleParams& v) {
  return TrackingController(o, ReferenceIndexing::kTime, v);
}
TrackingController ByPosition(const TrackingOptions& o, const VehicleParams& v) {
  return TrackingController(o, ReferenceIndexing::kPosition, v);
}

// Builds a controller of `type` from YAML option text, as a study would.
std::unique_ptr<Controller> Make(const std::string& type, const std::string& options_yaml, const VehicleParams& v) {
  YAML::Node resolved(YAML::NodeType::Map);
  ConfigMap options(ParseYaml("type: " + type + "\n" + options_yaml, "options.yaml"), "controllers[0]",
                    std::make_shared<const std::string>("options.yaml"), resolved);
  std::string read_type;
  options.Read("type", &read_type);
  return MakeController(type, ControllerContext{v, nullptr, {}}, options);
}

void ExpectSamePoint(const ReferencePoint& a, const ReferencePoint& b) {
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.z_m, b.z_m);
  EXPECT_EQ(a.u_mps, b.u_mps);
  EXPECT_EQ(a.w_mps, b.w_mps);
  EXPECT_EQ(a.ax_mps2, b.ax_mps2);
  EXPECT_EQ(a.az_mps2, b.az_mps2);
  EXPECT_EQ(a.pitch_rad, b.pitch_rad);
  EXPECT_EQ(a.pitch_rate_radps, b.pitch_rate_radps);
  EXPECT_EQ(a.pitch_accel_radps2, b.pitch_accel_radps2);
  EXPECT_EQ(a.pitch_jerk_radps3, b.pitch_jerk_radps3);
}

// ---- The law, reference by time (GTC) ----

TEST(TrackingTest, OnTheReferenceTheCommandIsTheFeedforward) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const double T = plan.duration_s();
  const TrackingController gtc = ByTime(TrackingOptions{}, v);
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
    // The thrust direction of f_des = m g b3(theta_d) is theta_d, to rounding of atan2.
    EXPECT_NEAR(out.pitch_command_rad, plan.AtTime(t).pitch_rad, 1e-12);
    EXPECT_EQ(out.reference.time_s, t);  // indexed by time
  }
}

TEST(TrackingTest, FeedforwardSwitches) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const double T = plan.duration_s();
  const double t = 0.3 * T;
  const State s = OnReference(plan.AtTime(t));
  const double theta = plan.AtTime(t).pitch_rad;

  TrackingOptions no_lag;
  no_lag.lag_compensation = false;
  EXPECT_NEAR(ByTime(no_lag, v).Compute(t, s, plan).command.moment_Nm, v.inertia_kgm2 * CubicPitchAccel(t, T), 1e-12);

  TrackingOptions no_pitch_ff = no_lag;
  no_pitch_ff.pitch_accel_feedforward = false;
  EXPECT_EQ(ByTime(no_pitch_ff, v).Compute(t, s, plan).command.moment_Nm, 0.0);

  // Without m a_d, f_des = m g e_z and F = m g cos(theta).
  TrackingOptions no_accel_ff;
  no_accel_ff.acceleration_feedforward = false;
  EXPECT_NEAR(ByTime(no_accel_ff, v).Compute(t, s, plan).command.thrust_N,
              v.mass_kg * v.gravity_mps2 * std::cos(theta), 1e-12);
}

// Regression (engine/core/plan.cc): outside [0, T_est] the reference used to carry the profile's end
// values of thetaddot and thetadddot (+-58 rad/s^2, -291 rad/s^3), so GTC kept commanding a
// nose-down moment of ~0.15 N m after T_est while holding pi/2 was planned. With the planned
// pitch, no moment at all on the held reference.
TEST(TrackingTest, NoMomentOnTheHeldReferenceOutsideThePlan) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  TrackingOptions planned;
  planned.pitch_command = PitchCommandSource::kPlanned;
  const TrackingController gtc = ByTime(planned, v);
  for (const double t : {-0.05, plan.duration_s() + 1e-9, plan.duration_s() + 0.05}) {
    const ControlOutput out = gtc.Compute(t, OnReference(plan.AtTime(t)), plan);
    EXPECT_EQ(out.command.moment_Nm, 0.0) << "t = " << t;
    // m g along b3 (the held contact attitude has zero planned acceleration, so f_des = m g e_z
    // and F = m g cos theta: 0 at pi/2, m g at 0).
    EXPECT_NEAR(out.command.thrust_N, v.mass_kg * v.gravity_mps2 * std::cos(out.reference.pitch_rad), 1e-12);
  }
}

// The same held reference under the thrust-direction command: f_des = m g e_z points up, so the
// law asks for the hover attitude, theta_c = 0, with no feedforward moment left over (only
// -k_theta theta): past T_est a geometric controller on a coasting reference pitches back.
TEST(TrackingTest, ThrustDirectionOnTheHeldReferenceAsksForTheHoverAttitude) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingOptions o;
  ASSERT_EQ(o.pitch_command, PitchCommandSource::kThrustDirection);
  const TrackingController gtc = ByTime(o, v);
  for (const double t : {-0.05, plan.duration_s() + 1e-9, plan.duration_s() + 0.05}) {
    const ControlOutput out = gtc.Compute(t, OnReference(plan.AtTime(t)), plan);
    EXPECT_EQ(out.pitch_command_rad, 0.0) << "t = " << t;
    EXPECT_NEAR(out.command.moment_Nm, -o.pitch_gain_Nmprad * out.reference.pitch_rad, 1e-15) << "t = " << t;
  }
}

TEST(TrackingTest, EachFeedbackTermActsWithItsGain) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingOptions o;
  const TrackingController gtc = ByTime(o, v);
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

TEST(TrackingTest, PitchCommandSources) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingOptions along_thrust;  // the default
  TrackingOptions planned_pitch;
  planned_pitch.pitch_command = PitchCommandSource::kPlanned;
  const TrackingController lee = ByTime(along_thrust, v);
  const TrackingController planned = ByTime(planned_pitch, v);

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

TEST(TrackingTest, PitchCommandSourceRoundTripsThroughText) {
  for (const PitchCommandSource s : {PitchCommandSource::kThrustDirection, PitchCommandSource::kPlanned}) {
    PitchCommandSource parsed = PitchCommandSource::kPlanned;
    ASSERT_TRUE(FromString(ToString(s), &parsed));
    EXPECT_EQ(parsed, s);
  }
}

// ---- The same law, reference by position (Mod) ----

TEST(TrackingTest, ByPositionTheReferenceIsThePlanAtTheVehiclesX) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingController mod = ByPosition(TrackingOptions{}, v);
  const TrackingController gtc = ByTime(TrackingOptions{}, v);
  // Before the start, across the manoeuvre, and past the contact point.
  for (const double x : {plan.start().x_m - 0.2, -0.8, -0.5, -0.2, -0.01, plan.contact().x_m + 0.05}) {
    State s{};
    s[kX] = x;
    s[kZ] = 0.3;  // off the reference: the lookup depends on x only
    s[kU] = 2.0;
    const ControlOutput out = mod.Compute(0.123, s, plan);
    SCOPED_TRACE("x = " + std::to_string(x));
    ExpectSamePoint(out.reference, plan.AtPosition(x));
    // The same law: exactly the time-indexed command at the plan's time for this x.
    const ControlOutput by_time = gtc.Compute(plan.TimeAtPosition(x), s, plan);
    ExpectSamePoint(out.reference, by_time.reference);
    EXPECT_EQ(out.command.thrust_N, by_time.command.thrust_N);
    EXPECT_EQ(out.command.moment_Nm, by_time.command.moment_Nm);
    EXPECT_EQ(out.pitch_command_rad, by_time.pitch_command_rad);
  }
}

TEST(TrackingTest, ByPositionTimeDoesNotEnter) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingController mod = ByPosition(TrackingOptions{}, v);
  State s = OnReference(plan.AtTime(0.2));
  s[kW] += 0.1;
  const ControlOutput a = mod.Compute(0.0, s, plan);
  const ControlOutput b = mod.Compute(0.35, s, plan);
  EXPECT_EQ(a.command.thrust_N, b.command.thrust_N);
  EXPECT_EQ(a.command.moment_Nm, b.command.moment_Nm);
}

TEST(TrackingTest, AheadOfScheduleByPositionLooksFurtherAlongThePlanThanByTime) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const TrackingController mod = ByPosition(TrackingOptions{}, v);
  const TrackingController gtc = ByTime(TrackingOptions{}, v);
  // At t = 0.2 s the vehicle is already where the plan puts it at 0.25 s.
  const double t = 0.2;
  const State s = OnReference(plan.AtTime(0.25));
  const ControlOutput by_position = mod.Compute(t, s, plan);
  const ControlOutput by_time = gtc.Compute(t, s, plan);
  EXPECT_EQ(by_time.reference.time_s, t);
  // 1e-9 s: the inverse table's accuracy (tests/engine/core/plan_test.cc).
  EXPECT_NEAR(by_position.reference.time_s, 0.25, 1e-9);
  EXPECT_GT(by_position.reference.pitch_rad, by_time.reference.pitch_rad);
  // On its own reference the vehicle gets the pure feedforward: thrust m g (1e-9 N: the state is
  // on the time-indexed point, 1e-9 s from the position-indexed one).
  EXPECT_NEAR(by_position.command.thrust_N, v.mass_kg * v.gravity_mps2, 1e-9);
  // GTC instead tracks the pitch planned for 50 ms earlier.
  EXPECT_LT(by_time.pitch_command_rad, by_position.pitch_command_rad);
}

// ---- The registry types ----

// "gtc" indexes by time and "mod" by position: off schedule (a vehicle 0.05 s ahead), their
// references differ in time, and each is the hand-built controller's, bit for bit.
TEST(TrackingTest, TheTypesGtcAndModAreTheLawByTimeAndByPosition) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const State ahead = OnReference(plan.AtTime(0.25));
  const double t = 0.2;
  const ControlOutput gtc = Make("gtc", "", v)->Compute(t, ahead, plan);
  const ControlOutput mod = Make("mod", "", v)->Compute(t, ahead, plan);
  EXPECT_EQ(gtc.reference.time_s, t);
  EXPECT_EQ(mod.reference.time_s, plan.TimeAtPosition(ahead[kX]));
  EXPECT_EQ(gtc.command.thrust_N, ByTime(TrackingOptions{}, v).Compute(t, ahead, plan).command.thrust_N);
  EXPECT_EQ(mod.command.moment_Nm, ByPosition(TrackingOptions{}, v).Compute(t, ahead, plan).command.moment_Nm);
}

TEST(TrackingTest, OptionsAreReadFromTheStudyByBothTypes) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const double T = plan.duration_s();
  for (const std::string type : {"gtc", "mod"}) {
    SCOPED_TRACE(type);
    const auto c = Make(type, "position_gain_Npm: 10\npitch_command: thrust_direction\nlag_compensation: false\n", v);
    const State on = OnReference(plan.AtTime(0.1));
    State low = on;
    low[kZ] -= 0.01;
    // On the time-indexed point both indexings look up the same reference, Mod's to the inverse
    // table's 1e-9 s (tests/engine/core/plan_test.cc): the pitch moves ~4e-9 rad in that time, a few
    // 1e-9 N m through k_theta and k_omega, hence 1e-8 for Mod against GTC's rounding-only 1e-12.
    const double tolerance = type == "gtc" ? 1e-12 : 1e-8;
    // k_p = 10 at t = 0.1 (theta_d = 0.29 rad): +10 * 0.01 * cos(theta_d).
    EXPECT_NEAR(c->Compute(0.1, low, plan).command.thrust_N - c->Compute(0.1, on, plan).command.thrust_N,
                0.1 * std::cos(plan.AtTime(0.1).pitch_rad), tolerance);
    EXPECT_NEAR(c->Compute(0.1, on, plan).command.moment_Nm, v.inertia_kgm2 * CubicPitchAccel(0.1, T), tolerance);
  }
}

TEST(TrackingTest, BothTypesRejectBadOptionsWithTheSameMessages) {
  const VehicleParams v;
  struct Bad { const char* yaml; const char* message; };
  const Bad cases[] = {
      {"velocity_gain_Nspm: -1\n", "options.yaml:2: controllers[0].velocity_gain_Nspm = -1. Violated constraint: "
                                   "velocity_gain_Nspm >= 0"},
      {"pitch_command: lee\n", "options.yaml:2: controllers[0].pitch_command = lee. Violated constraint: one of "
                               "thrust_direction, planned"},
      {"lag_compensation: 1\n", "options.yaml:2: controllers[0].lag_compensation = 1. Expected true or false"},
      {"k_p: 1\n", "options.yaml:2: unknown key controllers[0].k_p"},
      // The indexing is the type's, not a key.
      {"indexing: time\n", "options.yaml:2: unknown key controllers[0].indexing"},
  };
  for (const std::string type : {"gtc", "mod"}) {
    for (const Bad& bad : cases) {
      try {
        Make(type, bad.yaml, v);
        ADD_FAILURE() << type << " accepted " << bad.yaml;
      } catch (const ConfigError& e) {
        EXPECT_THAT(std::string(e.what()), HasSubstr(bad.message)) << type;
      }
    }
  }
}

// ---- Closed loop ----

// The nominal Case0 in closed loop lands on the planned contact state. The residual comes from what
// the feedforward leaves out: the plant starts with rotors at the plan's t = 0 speeds but the
// thrust ~ omega^2 lags its command (k_m = 20/s) in a way the first-order lead only approximately
// cancels; near pi/2 the thrust-direction command turns that small position error into a pitch
// error (f_des is nearly horizontal there, so a little vertical force tilts it). Observed (default
// solver and controllers), GTC: dt = -0.4 ms, dU = +0.013 m/s, W = +0.010 m/s,
// d(theta) = -0.010 rad, z = -2.0 mm, q = 0.031 rad/s; Mod the same to within 0.3 mrad and
// 1 mm/s. The bounds are about 1.5 to 3 times that, and a sixth or less of the success envelope
// (0.2 m/s, 0.1 rad, 5 cm), so a degraded tracker fails.
void ExpectNominalContactOnPlan(const std::string& controller_name) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study)));
  const int index = study.FindController(controller_name);
  ASSERT_GE(index, 0);
  Simulator simulator(study.simulation.solver);
  const Outcome o = simulator.Run(MakeClosedLoop(study, index, {}), MakeInitialState(study, index, {}), study.simulation.max_time_s);
  ASSERT_EQ(o.kind, OutcomeKind::kContact) << o.message;
  const ReferencePoint& planned = study.plan.contact();
  EXPECT_NEAR(o.time_s, study.plan.duration_s(), 0.002);     // s
  EXPECT_NEAR(o.state[kU], planned.u_mps, 0.03);             // m/s (planned 0.613)
  EXPECT_NEAR(o.state[kW], 0.0, 0.02);                       // m/s
  EXPECT_NEAR(o.state[kPitch], kHalfPi, 0.015);              // rad
  EXPECT_NEAR(o.state[kQ], 0.0, 0.05);                       // rad/s
  EXPECT_NEAR(o.state[kZ], study.plan_options.target_z_m, 0.008);  // m
}

TEST(TrackingTest, NominalClosedLoopLandsOnThePlanByTime) { ExpectNominalContactOnPlan("GTC"); }
TEST(TrackingTest, NominalClosedLoopLandsOnThePlanByPosition) { ExpectNominalContactOnPlan("Mod"); }

// The paper's claim for Case1 (Table 3: contact U 1.263 m/s under GTC, 1.010 under Mod, and W 0.344
// against 0.109): a vehicle that starts too fast lands slower and with less tangential speed when
// the reference follows its position. Only the ordering is checked; the magnitudes differ from the
// paper's (different contact speed of the plan, 0.613 here against the paper's 0.659).
TEST(TrackingTest, CaseOneLandsSlowerByPositionThanByTime) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study)));
  Perturbation faster{};
  faster[static_cast<std::size_t>(PerturbationTarget::kU0)] = 0.2;
  Simulator simulator(study.simulation.solver);
  const Outcome gtc = simulator.Run(MakeClosedLoop(study, study.FindController("GTC"), faster),
                                    MakeInitialState(study, study.FindController("GTC"), faster), study.simulation.max_time_s);
  const Outcome mod = simulator.Run(MakeClosedLoop(study, study.FindController("Mod"), faster),
                                    MakeInitialState(study, study.FindController("Mod"), faster), study.simulation.max_time_s);
  ASSERT_EQ(gtc.kind, OutcomeKind::kContact) << gtc.message;
  ASSERT_EQ(mod.kind, OutcomeKind::kContact) << mod.message;
  EXPECT_LT(mod.state[kU], gtc.state[kU]);
  EXPECT_LT(std::abs(mod.state[kW]), std::abs(gtc.state[kW]));
  // Both arrive early (the paper: 0.343 s and 0.348 s against T_est = 0.4 s; perch with the
  // thrust-direction command 0.378 s and 0.379 s, docs/reproduction.md).
  EXPECT_LT(gtc.time_s, study.plan.duration_s() - 0.015);
  EXPECT_LT(mod.time_s, study.plan.duration_s() - 0.015);
}

}  // namespace
}  // namespace perch
