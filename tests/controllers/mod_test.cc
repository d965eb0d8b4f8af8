// Tests for controllers/mod.h: the reference is the plan looked up at the vehicle's x (so time
// does not enter), a vehicle ahead of schedule is steered by a point further along the plan than
// GTC's, and in closed loop the nominal case lands on the plan while the paper's Case1 (20 cm/s too
// fast) lands slower than under GTC, as the paper's Table 3 reports.
#include "controllers/mod.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "controllers/gtc.h"
#include "engine/simulator.h"
#include "engine/study_reader.h"
#include "tests/controllers/reference_fixtures.h"

namespace perch {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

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

TEST(ModTest, ReferenceIsThePlanAtTheVehiclesPosition) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const ModController mod(GtcOptions{}, v);
  // Before the start, across the manoeuvre, and past the contact point.
  for (const double x : {plan.start().x_m - 0.2, -0.8, -0.5, -0.2, -0.01, plan.contact().x_m + 0.05}) {
    State s{};
    s[kX] = x;
    s[kZ] = 0.3;  // off the reference: the lookup depends on x only
    s[kU] = 2.0;
    const ControlOutput out = mod.Compute(0.123, s, plan);
    SCOPED_TRACE("x = " + std::to_string(x));
    ExpectSamePoint(out.reference, plan.AtPosition(x));
    // The command is the GTC law on that point.
    const ControlOutput law = GtcLaw(GtcOptions{}, v, s, plan.AtPosition(x));
    EXPECT_EQ(out.command.thrust_N, law.command.thrust_N);
    EXPECT_EQ(out.command.moment_Nm, law.command.moment_Nm);
  }
}

TEST(ModTest, TimeDoesNotEnter) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const ModController mod(GtcOptions{}, v);
  State s = OnReference(plan.AtTime(0.2));
  s[kW] += 0.1;
  const ControlOutput a = mod.Compute(0.0, s, plan);
  const ControlOutput b = mod.Compute(0.35, s, plan);
  EXPECT_EQ(a.command.thrust_N, b.command.thrust_N);
  EXPECT_EQ(a.command.moment_Nm, b.command.moment_Nm);
}

TEST(ModTest, AheadOfScheduleLooksFurtherAlongThePlanThanGtc) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  const ModController mod(GtcOptions{}, v);
  const GtcController gtc(GtcOptions{}, v);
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

// See tests/controllers/gtc_test.cc for the tolerance reasoning; Mod's nominal residuals are the
// same to within 0.5 mm and 0.4 mm/s (observed: dt = -0.4 ms, dU = +0.009 m/s, W = -0.005 m/s,
// d(theta) = -0.0014 rad, z = -2.6 mm).
TEST(ModTest, NominalClosedLoopLandsOnThePlan) {
  Study study;
  std::string error;
  ASSERT_TRUE(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study, &error)) << error;
  const int index = study.FindController("Mod");
  ASSERT_GE(index, 0);
  Simulator simulator(study.simulation.solver);
  const Outcome o = simulator.Run(MakeClosedLoop(study, index, {}), MakeInitialState(study, {}), study.simulation.max_time_s);
  ASSERT_EQ(o.kind, OutcomeKind::kContact) << o.message;
  EXPECT_NEAR(o.time_s, study.plan.duration_s(), 0.002);
  EXPECT_NEAR(o.state[kU], study.plan.contact().u_mps, 0.03);
  EXPECT_NEAR(o.state[kW], 0.0, 0.015);
  EXPECT_NEAR(o.state[kPitch], kHalfPi, 0.005);
  EXPECT_NEAR(o.state[kQ], 0.0, 0.05);
  EXPECT_NEAR(o.state[kZ], study.plan_options.target_z_m, 0.008);
}

// The paper's claim for Case1 (Table 3: contact U 1.263 m/s under GTC, 1.010 under Mod, and W 0.344
// against 0.109): a vehicle that starts too fast lands slower and with less tangential speed when
// the reference follows its position. Only the ordering is checked; the magnitudes differ from the
// paper's (different contact speed of the plan, 0.613 here against the paper's 0.659).
TEST(ModTest, CaseOneLandsSlowerThanUnderGtc) {
  Study study;
  std::string error;
  ASSERT_TRUE(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study, &error)) << error;
  Perturbation faster{};
  faster[static_cast<std::size_t>(PerturbationTarget::kU0)] = 0.2;
  Simulator simulator(study.simulation.solver);
  const Outcome gtc = simulator.Run(MakeClosedLoop(study, study.FindController("GTC"), faster),
                                    MakeInitialState(study, faster), study.simulation.max_time_s);
  const Outcome mod = simulator.Run(MakeClosedLoop(study, study.FindController("Mod"), faster),
                                    MakeInitialState(study, faster), study.simulation.max_time_s);
  ASSERT_EQ(gtc.kind, OutcomeKind::kContact) << gtc.message;
  ASSERT_EQ(mod.kind, OutcomeKind::kContact) << mod.message;
  EXPECT_LT(mod.state[kU], gtc.state[kU]);
  EXPECT_LT(std::abs(mod.state[kW]), std::abs(gtc.state[kW]));
  // Both arrive early (the paper: 0.343 s and 0.348 s against T_est = 0.4 s).
  EXPECT_LT(gtc.time_s, study.plan.duration_s() - 0.03);
  EXPECT_LT(mod.time_s, study.plan.duration_s() - 0.03);
}

}  // namespace
}  // namespace perch
