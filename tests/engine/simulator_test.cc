// Tests for engine/simulator.h: contact time and state against a tight-tolerance reference run,
// root finding against closed forms (free fall to the floor, coasting into the wall), each
// non-contact outcome with its reason, reuse of one Simulator after a failed run, Adams against
// BDF and KLU. The closed loop's own pieces are tests/engine/closed_loop_test.cc's, the options'
// checks tests/engine/simulation_options_test.cc's.
#include "engine/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "controllers/controller.h"
#include "engine/study/study_reader.h"
#include "tests/engine/tight_solver.h"

namespace perch {
namespace {

using ::testing::HasSubstr;


std::string PaperCasesPath() { return std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml"; }

// The paper's cases with its two controllers, GTC and Mod: the accuracy target of
// docs/performance.md (and so the bounds below) is stated for them. The TVLQR variants that the
// study also holds are stiffer after T_est and miss it on late contacts (docs/performance.md,
// "TVLQR"); they are checked in tests/controllers/tvlqr_test.cc.
Study LoadPaperCases() {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(PaperCasesPath(), &study)));
  std::erase_if(study.controllers, [](const ControllerSpec& c) { return c.type == "tvlqr"; });
  EXPECT_EQ(study.controllers.size(), 2u);
  return study;
}

const Case& FindCase(const Study& study, const std::string& name) {
  for (const Case& c : study.cases) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << "no case " << name;
  return study.cases.front();
}

// A fixed command: thrust and moment, whatever the state (the mixer then sets the rotors).
class FixedCommandController : public Controller {
 public:
  FixedCommandController(double thrust_N, double moment_Nm) : command_{thrust_N, moment_Nm} {}
  ControlOutput Compute(double, const State&, const Plan&) const override {
    ControlOutput out;
    out.command = command_;
    return out;
  }

 private:
  ThrustMoment command_;
};

// Returns a NaN thrust from `after_s` on: a controller bug in the middle of a run.
class NanAfterController : public Controller {
 public:
  explicit NanAfterController(double after_s, double hover_thrust_N) : after_s_(after_s), hover_N_(hover_thrust_N) {}
  ControlOutput Compute(double t_s, const State&, const Plan&) const override {
    ControlOutput out;
    out.command.thrust_N = t_s >= after_s_ ? std::numeric_limits<double>::quiet_NaN() : hover_N_;
    return out;
  }

 private:
  double after_s_, hover_N_;
};

// A closed loop around a stub controller, with the paper vehicle and its default plan (which the
// stubs ignore, but the loop needs).
struct StubLoop {
  StubLoop() {
    Status status;
    EXPECT_TRUE(IsOk(status = Plan::Build(vehicle, PlanOptions{}, &plan)));
    loop.plan = &plan;
    loop.nominal = vehicle;
    loop.plant = vehicle;
  }
  VehicleParams vehicle;
  Plan plan;
  ClosedLoop loop;
};

// The paper cases under the default solver (SolverOptions{}, Adams) against a tight run. What is
// checked is that the default tolerances resolve contact to well within what any result of the
// study is quoted to; the tight run is converged to ~1e-9 (tolerance 1e-11).
TEST(SimulatorTest, DefaultToleranceContactMatchesTightRun) {
  const Study study = LoadPaperCases();
  Simulator fast(study.simulation.solver);
  Simulator tight(TightSolver());
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    for (const char* case_name : {"Case0", "Case1"}) {
      const Perturbation& p = FindCase(study, case_name).perturbation;
      const ClosedLoop loop = MakeClosedLoop(study, controller, p);
      const State initial = MakeInitialState(study, controller, p);
      const Outcome a = fast.Run(loop, initial, study.simulation.max_time_s);
      const Outcome b = tight.Run(loop, initial, study.simulation.max_time_s);
      const std::string where = study.controllers[controller].name + " " + case_name;
      ASSERT_EQ(a.kind, OutcomeKind::kContact) << where << ": " << a.message;
      ASSERT_EQ(b.kind, OutcomeKind::kContact) << where << ": " << b.message;
      // Tolerances: the default run's global error is ~10 x rtol on quantities of order 1-3
      // (observed at rtol 3e-6: up to 8e-7 s, 3e-5 m/s, 2e-6 m, 2e-6 rad, 5e-5 rad/s); the bounds
      // are 3-50x that and 10x below the 3-decimal precision of the paper's Table 3.
      EXPECT_NEAR(a.time_s, b.time_s, 1e-5) << where;                  // s
      EXPECT_NEAR(a.state[kX], b.state[kX], 1e-9) << where;            // m: both are on the wall plane
      EXPECT_NEAR(a.state[kZ], b.state[kZ], 1e-5) << where;            // m
      EXPECT_NEAR(a.state[kU], b.state[kU], 1e-4) << where;            // m/s
      EXPECT_NEAR(a.state[kW], b.state[kW], 1e-4) << where;            // m/s
      EXPECT_NEAR(a.state[kPitch], b.state[kPitch], 1e-4) << where;    // rad
      EXPECT_NEAR(a.state[kQ], b.state[kQ], 1e-3) << where;            // rad/s (q is up to ~3 rad/s)
      // The wall plane itself (offset 0): root located to CVODE's root tolerance, ~1e-14 s * U.
      EXPECT_NEAR(b.state[kX], study.plan_options.wall_x_m, 1e-12) << where;
      EXPECT_GT(a.steps, 0);
      EXPECT_GT(b.steps, a.steps);
      EXPECT_TRUE(a.message.empty());
    }
  }
}

TEST(SimulatorTest, AdamsAndBdfAgreeOnTheNominalCase) {
  const Study study = LoadPaperCases();
  SolverOptions bdf = study.simulation.solver;
  bdf.method = IntegrationMethod::kBdf;
  Simulator adams_sim(study.simulation.solver);
  Simulator bdf_sim(bdf);
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    const ClosedLoop loop = MakeClosedLoop(study, controller, {});
    const State initial = MakeInitialState(study, controller, {});
    const Outcome a = adams_sim.Run(loop, initial, study.simulation.max_time_s);
    const Outcome b = bdf_sim.Run(loop, initial, study.simulation.max_time_s);
    ASSERT_EQ(a.kind, OutcomeKind::kContact) << a.message;
    ASSERT_EQ(b.kind, OutcomeKind::kContact) << b.message;
    // Two different methods at the default tolerances, each within a few 1e-5 of the truth on the
    // nominal case (BDF observed: 6e-6 s, 7e-5 m/s); bounds as above.
    EXPECT_NEAR(a.time_s, b.time_s, 1e-5);
    EXPECT_NEAR(a.state[kU], b.state[kU], 1e-4);
    EXPECT_NEAR(a.state[kW], b.state[kW], 1e-4);
    EXPECT_NEAR(a.state[kZ], b.state[kZ], 1e-5);
    EXPECT_NEAR(a.state[kPitch], b.state[kPitch], 1e-4);
    EXPECT_NEAR(a.state[kQ], b.state[kQ], 1e-3);
  }
}

TEST(SimulatorTest, FreeFallHitsTheFloorAtSqrtTwoHOverG) {
  StubLoop s;
  const FixedCommandController off(0.0, 0.0);  // the mixer gives zero speed on all rotors
  s.loop.controller = &off;
  s.loop.wall_x_m = 10.0;
  s.loop.floor_z_m = 0.0;
  const double h = 1.0;
  State initial{};
  initial[kZ] = h;  // at rest, rotors stopped
  Simulator simulator(SolverOptions{});
  const Outcome outcome = simulator.Run(s.loop, initial, 2.0);
  ASSERT_EQ(outcome.kind, OutcomeKind::kGroundStrike) << outcome.message;
  const double g = s.vehicle.gravity_mps2;
  const double expected_s = std::sqrt(2.0 * h / g);
  // 1e-6 s: z(t) is a quadratic, which Adams at full order integrates exactly, but the run restarts
  // at the plan's T_est = 0.40 s (SolverOptions::restart_at_plan_end) and the low-order restart
  // steps are only accurate to the tolerance (observed: 2e-7 s). CVODE's root location itself is
  // good to ~100 ulp of t.
  EXPECT_NEAR(outcome.time_s, expected_s, 1e-6);
  EXPECT_NEAR(outcome.state[kZ], 0.0, 1e-9);              // m: the root is located on z itself
  EXPECT_NEAR(outcome.state[kW], -g * expected_s, 1e-5);  // m/s: g times the time bound
  EXPECT_EQ(outcome.state[kX], 0.0);
  EXPECT_THAT(outcome.message, HasSubstr("z fell below the floor at 0 m"));
}

// Issue 14: the floor's root fires only on a downward crossing, so a start below the floor flew on
// under it (z = -2.89 m at a timeout, or a contact reported as a success).
TEST(SimulatorTest, StartingBelowTheFloorIsAGroundStrikeAtTimeZero) {
  StubLoop s;
  const double hover_thrust_N = s.vehicle.mass_kg * s.vehicle.gravity_mps2;
  const FixedCommandController hover(hover_thrust_N, 0.0);
  s.loop.controller = &hover;
  s.loop.wall_x_m = 0.5;
  s.loop.floor_z_m = 0.0;
  const double omega_hover = std::sqrt(hover_thrust_N / 4.0 / s.vehicle.thrust_coefficient_Ns2);
  State initial{};
  initial[kX] = -0.5;
  initial[kU] = 2.0;
  for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = omega_hover;
  Simulator simulator(SolverOptions{});
  for (const double z0 : {-2.0, -1e-9}) {
    initial[kZ] = z0;
    std::vector<TraceRow> trace;
    const Outcome outcome = simulator.Run(s.loop, initial, 1.0, &trace);
    EXPECT_EQ(outcome.kind, OutcomeKind::kGroundStrike) << "z0 = " << z0;
    EXPECT_EQ(outcome.time_s, 0.0);
    EXPECT_EQ(outcome.state, initial);
    EXPECT_EQ(outcome.steps, 0);
    EXPECT_THAT(outcome.message, HasSubstr("at t = 0 is below the floor at 0 m"));
    ASSERT_EQ(trace.size(), 1u);
  }
  // Just above it, hovering level into the wall: unaffected, the contact of the level coast at
  // (0.5 - (-0.5)) / 2 = 0.5 s with z where it started.
  initial[kZ] = 1e-9;
  const Outcome above = simulator.Run(s.loop, initial, 1.0);
  ASSERT_EQ(above.kind, OutcomeKind::kContact) << above.message;
  EXPECT_NEAR(above.time_s, 0.5, 1e-9);
  EXPECT_NEAR(above.state[kZ], 1e-9, 1e-12);
}

TEST(SimulatorTest, CoastingIntoTheWallStopsWhenThePadTouches) {
  // Level flight at hover thrust and constant U: contact when x + offset = wall.
  StubLoop s;
  const double hover_thrust_N = s.vehicle.mass_kg * s.vehicle.gravity_mps2;
  const FixedCommandController hover(hover_thrust_N, 0.0);
  s.loop.controller = &hover;
  s.loop.wall_x_m = 0.5;
  s.loop.mechanism_offset_m = 0.1;
  State initial{};
  initial[kX] = -0.5;
  initial[kU] = 2.0;
  const double omega_hover = std::sqrt(hover_thrust_N / 4.0 / s.vehicle.thrust_coefficient_Ns2);
  for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = omega_hover;
  Simulator simulator(SolverOptions{});
  const Outcome outcome = simulator.Run(s.loop, initial, 1.0);
  ASSERT_EQ(outcome.kind, OutcomeKind::kContact) << outcome.message;
  // (0.5 - 0.1 - (-0.5)) / 2 = 0.45 s. 1e-9 s: x(t) is linear (the hover residual acceleration is
  // ~1e-15 m/s^2), so only root location and rounding remain.
  EXPECT_NEAR(outcome.time_s, 0.45, 1e-9);
  EXPECT_NEAR(outcome.state[kX], 0.4, 1e-9);
  EXPECT_NEAR(outcome.state[kU], 2.0, 1e-12);
  EXPECT_NEAR(outcome.state[kZ], 0.0, 1e-12);
}

TEST(SimulatorTest, StartingAtOrPastTheWallIsAContactAtTimeZero) {
  StubLoop s;
  const FixedCommandController off(0.0, 0.0);
  s.loop.controller = &off;
  s.loop.wall_x_m = 1.0;
  s.loop.mechanism_offset_m = 0.25;
  Simulator simulator(SolverOptions{});
  for (const double x0 : {0.75, 0.8, 3.0}) {  // pad exactly at the wall, and past it
    State initial{};
    initial[kX] = x0;
    initial[kU] = 1.0;
    std::vector<TraceRow> trace;
    const Outcome outcome = simulator.Run(s.loop, initial, 1.0, &trace);
    EXPECT_EQ(outcome.kind, OutcomeKind::kContact) << "x0 = " << x0;
    EXPECT_EQ(outcome.time_s, 0.0);
    EXPECT_EQ(outcome.state, initial);
    EXPECT_EQ(outcome.steps, 0);
    ASSERT_EQ(trace.size(), 1u);
    EXPECT_EQ(trace[0].time_s, 0.0);
  }
}

TEST(SimulatorTest, TimeoutWhenTheWallIsNeverReached) {
  StubLoop s;
  const double hover_thrust_N = s.vehicle.mass_kg * s.vehicle.gravity_mps2;
  const FixedCommandController hover(hover_thrust_N, 0.0);
  s.loop.controller = &hover;
  s.loop.wall_x_m = 100.0;
  State initial{};
  initial[kU] = 1.0;
  const double omega_hover = std::sqrt(hover_thrust_N / 4.0 / s.vehicle.thrust_coefficient_Ns2);
  for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = omega_hover;
  Simulator simulator(SolverOptions{});
  const Outcome outcome = simulator.Run(s.loop, initial, 0.2);
  EXPECT_EQ(outcome.kind, OutcomeKind::kTimeout);
  EXPECT_EQ(outcome.time_s, 0.2);
  EXPECT_NEAR(outcome.state[kX], 0.2, 1e-12);  // m: constant U = 1 m/s
  EXPECT_THAT(outcome.message, HasSubstr("no contact within 0.2 s"));
}

TEST(SimulatorTest, TooManyStepsIsAnOutcome) {
  const Study study = LoadPaperCases();
  SolverOptions options = study.simulation.solver;
  options.max_steps = 3;
  Simulator simulator(options);
  const Outcome outcome =
      simulator.Run(MakeClosedLoop(study, 0, {}), MakeInitialState(study, 0, {}), study.simulation.max_time_s);
  EXPECT_EQ(outcome.kind, OutcomeKind::kTooManySteps) << outcome.message;
  EXPECT_EQ(outcome.steps, 3);
  EXPECT_GT(outcome.time_s, 0.0);
  EXPECT_LT(outcome.time_s, 0.4);  // stopped early, well before the planned contact
  EXPECT_THAT(outcome.message, HasSubstr("3 steps"));
}

// Regression (SUNDIALS 6.4 fixed-point solver): a NaN in the middle of an Adams run used to be
// retried with ever smaller steps towards t = 0.1 until the 20000-step limit, and was reported as
// too_many_steps. It must stop at once as non_finite, with either method.
TEST(SimulatorTest, NonFiniteCommandIsRecordedAndTheSimulatorCanBeReused) {
  for (const IntegrationMethod method : {IntegrationMethod::kAdams, IntegrationMethod::kBdf}) {
    SCOPED_TRACE(ToString(method));
    const Study study = LoadPaperCases();
    SolverOptions solver = study.simulation.solver;
    solver.method = method;
    Simulator reused(solver);

    // A good run first, so that the failing one goes through CVodeReInit, as in a batch.
    const ClosedLoop good = MakeClosedLoop(study, 0, {});
    const State initial = MakeInitialState(study, 0, {});
    const Outcome before = reused.Run(good, initial, study.simulation.max_time_s);
    ASSERT_EQ(before.kind, OutcomeKind::kContact) << before.message;

    const NanAfterController broken(0.1, study.vehicle.mass_kg * study.vehicle.gravity_mps2);
    ClosedLoop bad = good;
    bad.controller = &broken;
    const Outcome failed = reused.Run(bad, initial, study.simulation.max_time_s);
    EXPECT_EQ(failed.kind, OutcomeKind::kNonFinite);
    EXPECT_THAT(failed.message, HasSubstr("non-finite"));
    EXPECT_GE(failed.time_s, 0.0);
    EXPECT_LE(failed.time_s, 0.1 + 1e-12);  // stopped at the last step before the NaN
    EXPECT_LT(failed.steps, 200);           // a nominal run to contact takes ~50

    // A NaN from the very first call (CVODE's first right-hand side) is recorded the same way.
    const NanAfterController broken_at_once(0.0, 0.0);
    bad.controller = &broken_at_once;
    const Outcome failed_at_once = reused.Run(bad, initial, study.simulation.max_time_s);
    EXPECT_EQ(failed_at_once.kind, OutcomeKind::kNonFinite) << failed_at_once.message;

    // The same Simulator then runs the good case exactly as a fresh one does.
    const Outcome after = reused.Run(good, initial, study.simulation.max_time_s);
    Simulator fresh(solver);
    const Outcome reference = fresh.Run(good, initial, study.simulation.max_time_s);
    ASSERT_EQ(after.kind, OutcomeKind::kContact) << after.message;
    EXPECT_EQ(after.time_s, reference.time_s);
    EXPECT_EQ(after.state, reference.state);
    EXPECT_EQ(after.steps, reference.steps);
    EXPECT_EQ(after.time_s, before.time_s);
  }
}

TEST(SimulatorTest, NonFiniteInitialStateIsRejectedWithoutIntegrating) {
  StubLoop s;
  const FixedCommandController off(0.0, 0.0);
  s.loop.controller = &off;
  State initial{};
  initial[kW] = std::numeric_limits<double>::infinity();
  Simulator simulator(SolverOptions{});
  const Outcome outcome = simulator.Run(s.loop, initial, 1.0);
  EXPECT_EQ(outcome.kind, OutcomeKind::kNonFinite);
  EXPECT_THAT(outcome.message, HasSubstr("initial state is not finite"));
}

TEST(SimulatorTest, TraceRowsAreEvenlySpacedAndEndAtTheOutcome) {
  const Study study = LoadPaperCases();
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  const Outcome outcome = simulator.Run(MakeClosedLoop(study, 0, {}), MakeInitialState(study, 0, {}),
                                        study.simulation.max_time_s, &trace, 0.01);
  ASSERT_EQ(outcome.kind, OutcomeKind::kContact);
  // Rows at 0, 0.01, ..., then the contact itself.
  ASSERT_GE(trace.size(), 41u);
  for (std::size_t i = 0; i + 1 < trace.size(); ++i) EXPECT_NEAR(trace[i].time_s, 0.01 * i, 1e-12) << i;
  EXPECT_EQ(trace.back().time_s, outcome.time_s);
  EXPECT_EQ(trace.back().state, outcome.state);
  EXPECT_EQ(trace.front().state, MakeInitialState(study, 0, {}));
  // The trace does not change the run.
  const Outcome untraced = simulator.Run(MakeClosedLoop(study, 0, {}), MakeInitialState(study, 0, {}),
                                         study.simulation.max_time_s);
  EXPECT_EQ(untraced.time_s, outcome.time_s);
  EXPECT_EQ(untraced.state, outcome.state);
}

// BDF with KLU on the analytic Jacobian, and BDF-dense on the analytic and on CVODE's own
// difference-quotient Jacobian, against Adams on the paper cases (bounds as in the test above:
// each method within ~1e-5 of the truth at rtol 1e-6).
TEST(SimulatorTest, BdfWithKluAndDenseAgreeWithAdams) {
  const Study study = LoadPaperCases();
  SolverOptions adams = study.simulation.solver;
  adams.relative_tolerance = 1e-6;  // the bounds below are for rtol 1e-6
  // BDF's error per unit tolerance is larger (Mod's Case1 at rtol 1e-6: 1.5e-4 m/s off in U), so
  // BDF runs at 1e-7 with CVODE's own order and convergence settings.
  SolverOptions bdf = adams;
  bdf.method = IntegrationMethod::kBdf;
  bdf.relative_tolerance = 1e-7;
  bdf.max_order = 0;
  bdf.nonlinear_convergence_coefficient = 0.0;
  SolverOptions klu = bdf, dense = bdf, quotient = bdf;
  klu.linear_solver = LinearSolverKind::kKlu;
  quotient.jacobian = JacobianSource::kDifferenceQuotient;
  Simulator adams_sim(adams), klu_sim(klu), dense_sim(dense), quotient_sim(quotient);
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    for (const Case& c : study.cases) {
      const ClosedLoop loop = MakeClosedLoop(study, controller, c.perturbation);
      const State initial = MakeInitialState(study, controller, c.perturbation);
      const Outcome a = adams_sim.Run(loop, initial, study.simulation.max_time_s);
      for (Simulator* other : {&klu_sim, &dense_sim, &quotient_sim}) {
        const Outcome b = other->Run(loop, initial, study.simulation.max_time_s);
        const std::string where = study.controllers[controller].name + " " + c.name;
        ASSERT_EQ(a.kind, b.kind) << where << ": " << b.message;
        if (a.kind != OutcomeKind::kContact) continue;
        EXPECT_NEAR(a.time_s, b.time_s, 1e-5) << where;
        EXPECT_NEAR(a.state[kU], b.state[kU], 1e-4) << where;
        EXPECT_NEAR(a.state[kW], b.state[kW], 1e-4) << where;
        EXPECT_NEAR(a.state[kZ], b.state[kZ], 1e-5) << where;
        EXPECT_NEAR(a.state[kPitch], b.state[kPitch], 1e-4) << where;
      }
    }
  }
}

// A new Outcome is "not run", not a failure; the runs above show that each way a run ends writes a
// kind of its own, the two that end before integrating included.
TEST(SimulatorTest, ANewOutcomeIsNotRunAndEveryRunSetsItsKind) {
  EXPECT_EQ(Outcome{}.kind, OutcomeKind::kNotRun);
  EXPECT_EQ(ToString(Outcome{}.kind), "not_run");
  StubLoop stub;
  FixedCommandController hover(stub.vehicle.mass_kg * stub.vehicle.gravity_mps2, 0.0);
  stub.loop.controller = &hover;
  stub.loop.wall_x_m = 10.0;
  Simulator simulator{SolverOptions{}};
  State initial = stub.plan.InitialState(stub.vehicle);
  EXPECT_EQ(simulator.Run(stub.loop, initial, 0.05).kind, OutcomeKind::kTimeout);
  State touching = initial;
  touching[kX] = stub.loop.wall_x_m;
  EXPECT_EQ(simulator.Run(stub.loop, touching, 0.05).kind, OutcomeKind::kContact);
  State broken = initial;
  broken[kU] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(simulator.Run(stub.loop, broken, 0.05).kind, OutcomeKind::kNonFinite);
}

TEST(SimulatorTest, EnumsRoundTripThroughText) {
  for (const OutcomeKind k : {OutcomeKind::kContact, OutcomeKind::kGroundStrike, OutcomeKind::kTimeout,
                              OutcomeKind::kTooManySteps, OutcomeKind::kNonFinite, OutcomeKind::kSolverFailure,
                              OutcomeKind::kWallClockLimit, OutcomeKind::kNotRun}) {
    OutcomeKind parsed = OutcomeKind::kContact;
    ASSERT_TRUE(FromString(ToString(k), &parsed)) << ToString(k);
    EXPECT_EQ(parsed, k);
  }
  OutcomeKind untouched = OutcomeKind::kTimeout;
  EXPECT_FALSE(FromString("crash", &untouched));
  EXPECT_EQ(untouched, OutcomeKind::kTimeout);
  EXPECT_EQ(ToString(OutcomeKind::kGroundStrike), "ground_strike");
}

}  // namespace
}  // namespace perch
