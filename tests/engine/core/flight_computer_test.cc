// Tests for engine/core/flight_computer.h and the discrete loop of engine/simulator.cc: the options'
// checks, the zero-order hold against the rotors' exact exponential response to a staircase, tick
// times, the pose delay (also before t = 0) against a straight-line flight, the sensor noise's
// statistics and reproducibility, convergence to the continuous law as the rate grows, the study
// keys, and the same records on 1 and 2 threads.
#include "engine/core/flight_computer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "controllers/controller.h"
#include "engine/batch.h"
#include "engine/sensitivity.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "engine/sampling/perturbation_design.h"
#include "tests/engine/tight_solver.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

TEST(FlightComputerTest, OptionChecksNameTheKey) {
  Status status;
  FlightComputer fc;
  EXPECT_TRUE(IsOk(status = fc.IsValid()));  // continuous
  fc.rate_hz = -1.0;
  EXPECT_FALSE(IsOk(status = fc.IsValid()));
  EXPECT_THAT(status.message, HasSubstr("flight_computer.rate_hz = -1. Violated constraint: 0 <= rate_hz"));
  fc = {};
  fc.noise_stddev[2] = 0.01;  // noise on a continuous law
  EXPECT_FALSE(IsOk(status = fc.IsValid()));
  EXPECT_THAT(status.message, HasSubstr("rate_hz > 0 when pose_delay_s or noise is set"));
  fc.rate_hz = 500.0;
  EXPECT_TRUE(IsOk(status = fc.IsValid()));
  fc.noise_stddev[4] = -0.1;
  EXPECT_FALSE(IsOk(status = fc.IsValid()));
  EXPECT_THAT(status.message, HasSubstr("flight_computer.noise.w_mps = -0.1"));
  fc.noise_stddev[4] = 0.0;
  fc.pose_delay_s = 2.0;
  EXPECT_FALSE(IsOk(status = fc.IsValid()));
  EXPECT_THAT(status.message, HasSubstr("flight_computer.pose_delay_s = 2"));
}

TEST(FlightComputerTest, MeasuredStateTakesTheDelayedPoseAndAddsScaledNoise) {
  FlightComputer fc;
  fc.rate_hz = 100.0;
  fc.noise_stddev = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  State now{};
  for (std::size_t i = 0; i < kStateSize; ++i) now[i] = 10.0 + static_cast<double>(i);
  const State m = MeasuredState(fc, now, {1.0, 2.0, 3.0}, {1.0, -1.0, 2.0, -2.0, 0.5, 0.0});
  EXPECT_DOUBLE_EQ(m[kX], 1.0 + 0.1);
  EXPECT_DOUBLE_EQ(m[kZ], 2.0 - 0.2);
  EXPECT_DOUBLE_EQ(m[kPitch], 3.0 + 0.6);
  EXPECT_DOUBLE_EQ(m[kU], 13.0 - 0.8);
  EXPECT_DOUBLE_EQ(m[kW], 14.0 + 0.25);
  EXPECT_DOUBLE_EQ(m[kQ], 15.0);
  for (std::size_t i = kRotor1; i < kStateSize; ++i) EXPECT_EQ(m[i], now[i]);  // rotors exact
}

// Thrust from the tick's time (a ramp the hold turns into a staircase) and, optionally, a log of
// what each tick saw. One instance per test; the log is written from one thread.
class RecordingController : public Controller {
 public:
  RecordingController(double thrust0_N, double ramp_Nps) : thrust0_N_(thrust0_N), ramp_Nps_(ramp_Nps) {}
  ControlOutput Compute(double t_s, const State& measured, const Plan&) const override {
    calls.emplace_back(t_s, measured);
    ControlOutput out;
    out.command.thrust_N = thrust0_N_ + ramp_Nps_ * t_s;
    return out;
  }
  mutable std::vector<std::pair<double, State>> calls;

 private:
  double thrust0_N_, ramp_Nps_;
};

struct StubLoop {
  explicit StubLoop(const Controller* controller) {
    Status status;
    EXPECT_TRUE(IsOk(status = Plan::Build(vehicle, PlanOptions{}, &plan)));
    loop.plan = &plan;
    loop.controller = controller;
    loop.nominal = vehicle;
    loop.plant = vehicle;
    loop.flight_computer = &computer;
    loop.wall_x_m = 100.0;
    loop.floor_z_m = -100.0;
    computer.rate_hz = 500.0;
    initial[kU] = 1.0;   // straight, level flight at hover thrust: x = t, z = 0.5 t
    initial[kW] = 0.5;
    for (std::size_t i = 0; i < 4; ++i) initial[kRotor1 + i] = vehicle.HoverRotorSpeed();
  }
  VehicleParams vehicle;
  Plan plan;
  FlightComputer computer;
  ClosedLoop loop;
  State initial{};
};

TEST(FlightComputerTest, ZeroOrderHoldGivesTheRotorsExactExponentialStaircase) {
  const VehicleParams v;
  const double weight_N = v.mass_kg * v.gravity_mps2;
  const RecordingController ramp(0.8 * weight_N, 8.0 * weight_N);  // 0.8 -> 1.2 weights over 0.05 s
  StubLoop stub(&ramp);
  Simulator simulator(TightSolver());
  const double t_end = 0.05;  // ticks 0..24; the one at t_end is not taken
  const Outcome o = simulator.Run(stub.loop, stub.initial, t_end);
  ASSERT_EQ(o.kind, OutcomeKind::kTimeout) << o.message;
  ASSERT_EQ(ramp.calls.size(), 25u);
  // Independent truth: d(omega)/dt = k (c_j - omega) with c_j constant over tick j's interval.
  double omega = v.HoverRotorSpeed();
  const double h = 1.0 / 500.0;
  for (int j = 0; j < 25; ++j) {
    const double c = std::sqrt((0.8 * weight_N + 8.0 * weight_N * j * h) / (4.0 * v.thrust_coefficient_Ns2));
    omega = c + (omega - c) * std::exp(-v.motor_gain_per_s * h);
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(o.state[kRotor1 + i], omega, 1e-8 * omega);
  // The continuous law on the same ramp ends elsewhere: the hold is what the test sees.
  StubLoop continuous(&ramp);
  continuous.computer.rate_hz = 0.0;
  const Outcome c = simulator.Run(continuous.loop, continuous.initial, t_end);
  EXPECT_GT(std::abs(c.state[kRotor1] - omega), 1e-3);
}

TEST(FlightComputerTest, TicksAtExactTimesSeeThePoseDelayedAndTheRatesNow) {
  for (double delay_s : {0.0, 0.0035, 0.004}) {  // none, between ticks, a whole number of ticks
    const VehicleParams v;
    const RecordingController hover(v.mass_kg * v.gravity_mps2, 0.0);
    StubLoop stub(&hover);
    stub.computer.pose_delay_s = delay_s;
    Simulator simulator(TightSolver());
    const Outcome o = simulator.Run(stub.loop, stub.initial, 0.1);
    ASSERT_EQ(o.kind, OutcomeKind::kTimeout) << "delay " << delay_s << ": " << o.message << " at " << o.time_s;
    ASSERT_EQ(hover.calls.size(), 50u) << delay_s;
    for (std::size_t k = 0; k < hover.calls.size(); ++k) {
      const double t = hover.calls[k].first;
      const State& m = hover.calls[k].second;
      EXPECT_EQ(t, static_cast<double>(k) / 500.0);
      // Before t = delay the pose is the approach extrapolated back, the same straight line.
      EXPECT_NEAR(m[kX], t - delay_s, 1e-9) << "delay " << delay_s << " tick " << k;
      EXPECT_NEAR(m[kZ], 0.5 * (t - delay_s), 1e-9) << "delay " << delay_s << " tick " << k;
      EXPECT_NEAR(m[kU], 1.0, 1e-9);
      EXPECT_NEAR(m[kW], 0.5, 1e-9);
    }
  }
}

TEST(FlightComputerTest, NoiseHasItsStandardDeviationsAndIsAPureFunctionOfSeedAndIndex) {
  const VehicleParams v;
  const RigidBodyValues sigma = {0.01, 0.02, 0.03, 0.04, 0.05, 0.06};
  std::vector<std::array<double, 6>> errors;
  std::vector<std::vector<std::pair<double, State>>> logs;
  for (std::uint64_t index = 0; index < 10; ++index) {
    const RecordingController hover(v.mass_kg * v.gravity_mps2, 0.0);
    StubLoop stub(&hover);
    stub.computer.noise_stddev = sigma;
    stub.loop.noise_seed = 7;
    stub.loop.noise_index = index;
    Simulator simulator(TightSolver());
    ASSERT_EQ(simulator.Run(stub.loop, stub.initial, 1.0).kind, OutcomeKind::kTimeout);
    for (const auto& [t, m] : hover.calls) {
      errors.push_back({m[kX] - t, m[kZ] - 0.5 * t, m[kPitch], m[kU] - 1.0, m[kW] - 0.5, m[kQ]});
    }
    logs.push_back(hover.calls);
  }
  const double n = static_cast<double>(errors.size());
  ASSERT_EQ(errors.size(), 5000u);
  for (std::size_t c = 0; c < 6; ++c) {
    double sum = 0.0, squares = 0.0;
    for (const auto& e : errors) sum += e[c];
    const double mean = sum / n;
    for (const auto& e : errors) squares += (e[c] - mean) * (e[c] - mean);
    const double stddev = std::sqrt(squares / (n - 1.0));
    EXPECT_LT(std::abs(mean), 4.0 * sigma[c] / std::sqrt(n)) << c;     // 4 standard errors
    EXPECT_NEAR(stddev / sigma[c], 1.0, 4.0 / std::sqrt(2.0 * n)) << c;  // 4 standard errors
  }
  double xz = 0.0;
  for (const auto& e : errors) xz += e[0] * e[1];
  EXPECT_LT(std::abs(xz / n / (sigma[0] * sigma[1])), 4.0 / std::sqrt(n));  // channels independent
  // The same (seed, index) again: the same noise, bit for bit; another index: another noise.
  const RecordingController hover(v.mass_kg * v.gravity_mps2, 0.0);
  StubLoop again(&hover);
  again.computer.noise_stddev = sigma;
  again.loop.noise_seed = 7;
  again.loop.noise_index = 3;
  Simulator simulator(TightSolver());
  simulator.Run(again.loop, again.initial, 1.0);
  ASSERT_EQ(hover.calls.size(), logs[3].size());
  for (std::size_t k = 0; k < hover.calls.size(); ++k) EXPECT_EQ(hover.calls[k].second, logs[3][k].second);
  EXPECT_NE(logs[3][10].second[kX], logs[4][10].second[kX]);
}

// GTC on the paper's nominal run: as the rate grows the discrete law tends to the continuous one,
// about as 1 / rate (the hold lags the law by half a period on average). Tight tolerances, so that
// the solver's error stays far below the 20 kHz difference.
TEST(FlightComputerTest, ContactTendsToTheContinuousLawAsTheRateGrows) {
  Study study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study)));
  Simulator simulator(TightSolver());
  auto contact_speed = [&](double rate_hz) {
    study.controllers[0].flight_computer.rate_hz = rate_hz;
    const Outcome o = simulator.Run(MakeClosedLoop(study, 0, Perturbation{}), MakeInitialState(study, 0, Perturbation{}),
                                    study.simulation.max_time_s);
    EXPECT_EQ(o.kind, OutcomeKind::kContact) << rate_hz << ": " << o.message;
    return o.state[kU];
  };
  const double continuous = contact_speed(0.0);
  const double e200 = std::abs(contact_speed(200.0) - continuous);
  const double e2000 = std::abs(contact_speed(2000.0) - continuous);
  const double e20000 = std::abs(contact_speed(20000.0) - continuous);
  std::printf("contact U error: 200 Hz %.3g, 2 kHz %.3g, 20 kHz %.3g m/s\n", e200, e2000, e20000);
  EXPECT_GT(e200, 1e-3);
  EXPECT_LT(e2000, e200 / 4.0);
  EXPECT_LT(e20000, e2000 / 4.0);
}

// The method perch used before issue 15, kept as the independent reference: CVODE restarted at
// every tick, the rotors integrated with the rigid body, at tight tolerances.
SolverOptions TightRestartAtEveryTick() {
  SolverOptions tight = TightSolver();
  tight.discrete_integrator = Integrator::kCvode;
  tight.tick_crossing = TickCrossing::kReinit;
  tight.exact_rotor_lag = false;
  return tight;
}

// Worst contact-speed error of `options` against TightRestartAtEveryTick over the wind and noise
// study's first `samples` samples on its 500 Hz controllers `first` to `last` (GTC-500Hz is 3,
// Mod-500Hz 4, LQR-500Hz 5); the outcome kinds must agree.
double WorstDiscreteContactError(const SolverOptions& options, std::uint64_t samples, std::size_t first = 3,
                                 std::size_t last = 5) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  const PerturbationDesign design(study.monte_carlo, samples, study.monte_carlo.seed);
  Simulator fast(options);
  Simulator tight(TightRestartAtEveryTick());
  double worst = 0.0;
  int contacts = 0;
  for (std::uint64_t i = 0; i < samples; ++i) {
    const Perturbation p = design.Draw(i);
    for (std::size_t k = first; k <= last; ++k) {
      EXPECT_TRUE(study.controllers[k].flight_computer.IsDiscrete()) << k;
      const ClosedLoop loop = MakeClosedLoop(study, k, p, i);
      const Outcome a = fast.Run(loop, MakeInitialState(study, k, p), study.simulation.max_time_s);
      const Outcome b = tight.Run(loop, MakeInitialState(study, k, p), study.simulation.max_time_s);
      EXPECT_EQ(a.kind, b.kind) << i << " " << k << ": " << a.message << " / " << b.message;
      if (a.kind == OutcomeKind::kContact && b.kind == OutcomeKind::kContact) {
        worst = std::max(worst, std::abs(a.state[kU] - b.state[kU]));
        ++contacts;
      }
    }
  }
  EXPECT_GE(contacts, static_cast<int>(samples * (last + 1 - first) / 2));
  return worst;
}

// Issue 15: at the default tolerance GTC, Mod and LQR on the 500 Hz computer meet the accuracy
// target of docs/performance.md. Restarting CVODE at every tick, as before, GTC and Mod missed it
// (7e-4 m/s at rtol 1e-6, the benchmark's "reinit every tick" rows), and CVODE's best crossing
// still misses it for LQR-500Hz (3.4e-3); ARKODE's ERK, the default, meets it for all three with
// a margin of about 1000 on these samples (5e-8 and 1e-7 m/s).
TEST(FlightComputerTest, DefaultToleranceOnA500HzComputerMeetsTheAccuracyTarget) {
  const double gtc_mod = WorstDiscreteContactError(SolverOptions{}, 16, 3, 4);
  const double lqr = WorstDiscreteContactError(SolverOptions{}, 16, 5, 5);
  std::printf("worst contact U error at the default tolerance, 500 Hz: GTC and Mod %.3g, LQR %.3g m/s\n", gtc_mod,
              lqr);
  EXPECT_LT(gtc_mod, 1e-4);
  EXPECT_LT(lqr, 1e-4);
}

// Every way of crossing a tick solves the same equations: at tight tolerances each agrees with the
// reference (the old method) far below the accuracy target.
TEST(FlightComputerTest, EveryTickCrossingConvergesToTheRestartAtEveryTick) {
  for (TickCrossing crossing : {TickCrossing::kContinue, TickCrossing::kReinit, TickCrossing::kReinitLastStep}) {
    for (bool exact : {true, false}) {
      SolverOptions options = TightSolver();
      options.discrete_integrator = Integrator::kCvode;
      options.tick_crossing = crossing;
      options.exact_rotor_lag = exact;
      EXPECT_LT(WorstDiscreteContactError(options, 3), 1e-6) << ToString(crossing) << " exact " << exact;
    }
  }
}

// ARKODE's explicit Runge-Kutta pairs solve the same equations as CVODE's restarts: every order,
// with the exact lag and with the rotors integrated (where a tick resets ERK's first stage).
TEST(FlightComputerTest, EveryErkOrderConvergesToTheRestartAtEveryTick) {
  for (int order : {3, 4, 5}) {
    for (bool exact : {true, false}) {
      SolverOptions options = TightSolver();
      options.discrete_integrator = Integrator::kErk;
      options.erk_order = order;
      options.exact_rotor_lag = exact;
      EXPECT_LT(WorstDiscreteContactError(options, 3), 1e-6) << "order " << order << " exact " << exact;
    }
  }
}

// CVODE's best crossing (the default before ARKODE's ERK) still meets the target for GTC and Mod.
TEST(FlightComputerTest, CvodeAdamsOnA500HzComputerMeetsTheAccuracyTarget) {
  SolverOptions options;
  options.discrete_integrator = Integrator::kCvode;
  EXPECT_LT(WorstDiscreteContactError(options, 16, 3, 4), 1e-4);
}

// ERKStepReInit starts a run afresh (counters, step-size and error history): a discrete run after
// other discrete runs on the same simulator is bit for bit a fresh simulator's, so a replayed
// sample reproduces its batch record whatever ran before it on that thread.
TEST(FlightComputerTest, AnErkRunDoesNotDependOnTheRunBeforeIt) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  const PerturbationDesign design(study.monte_carlo, 3, study.monte_carlo.seed);
  Simulator used{SolverOptions{}}, fresh{SolverOptions{}};
  for (std::uint64_t i = 0; i < 2; ++i) {
    const Perturbation p = design.Draw(i);
    for (std::size_t k : {3u, 5u}) used.Run(MakeClosedLoop(study, k, p, i), MakeInitialState(study, k, p), study.simulation.max_time_s);
  }
  const Perturbation p = design.Draw(2);
  const Outcome a = used.Run(MakeClosedLoop(study, 4, p, 2), MakeInitialState(study, 4, p), study.simulation.max_time_s);
  const Outcome b = fresh.Run(MakeClosedLoop(study, 4, p, 2), MakeInitialState(study, 4, p), study.simulation.max_time_s);
  ASSERT_EQ(a.kind, OutcomeKind::kContact) << a.message;
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations);
  EXPECT_EQ(a.time_s, b.time_s);
}

// The rotors under the hold at the default tolerance, at the end and in every trace row (ticks and
// between them), against the closed form: exact, not integrated (SolverOptions::exact_rotor_lag).
TEST(FlightComputerTest, ExactRotorLagIsTheClosedFormAtTheDefaultTolerance) {
  const VehicleParams v;
  const double weight_N = v.mass_kg * v.gravity_mps2;
  const RecordingController ramp(0.8 * weight_N, 8.0 * weight_N);
  StubLoop stub(&ramp);
  Simulator simulator(SolverOptions{});
  std::vector<TraceRow> trace;
  const Outcome o = simulator.Run(stub.loop, stub.initial, 0.05, &trace, 0.0005);
  ASSERT_EQ(o.kind, OutcomeKind::kTimeout) << o.message;
  const double h = 1.0 / 500.0;
  auto command = [&](int j) { return std::sqrt((0.8 * weight_N + 8.0 * weight_N * j * h) / (4.0 * v.thrust_coefficient_Ns2)); };
  auto omega_at = [&](double t) {  // independent of the simulator: tick by tick from hover
    double omega = v.HoverRotorSpeed();
    int j = 0;
    for (; (j + 1) * h <= t + 1e-15; ++j) omega = command(j) + (omega - command(j)) * std::exp(-v.motor_gain_per_s * h);
    return command(j) + (omega - command(j)) * std::exp(-v.motor_gain_per_s * (t - j * h));
  };
  ASSERT_GE(trace.size(), 100u);
  for (const TraceRow& row : trace) {
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(row.state[kRotor1 + i], omega_at(row.time_s), 1e-12 * omega_at(row.time_s)) << row.time_s;
    }
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(o.state[kRotor1 + i], omega_at(0.05), 1e-12 * omega_at(0.05));
}

// The initial step of TickCrossing::kReinitLastStep does not outlive its run: the next run on the
// same simulator (here a continuous one) is bit for bit a fresh simulator's.
TEST(FlightComputerTest, ReinitWithTheLastStepLeavesTheNextRunAlone) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  SolverOptions options;
  options.tick_crossing = TickCrossing::kReinitLastStep;
  Simulator used(options), fresh(options);
  const Perturbation p{};
  const Outcome discrete = used.Run(MakeClosedLoop(study, 3, p, 0), MakeInitialState(study, 3, p), study.simulation.max_time_s);
  ASSERT_EQ(discrete.kind, OutcomeKind::kContact) << discrete.message;
  const Outcome a = used.Run(MakeClosedLoop(study, 0, p, 0), MakeInitialState(study, 0, p), study.simulation.max_time_s);
  const Outcome b = fresh.Run(MakeClosedLoop(study, 0, p, 0), MakeInitialState(study, 0, p), study.simulation.max_time_s);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.time_s, b.time_s);
}

const char* kStudyHead = R"(name: fc
flight_computer: {rate_hz: 500, pose_delay_s: 0.004, noise: {x_m: 0.002, q_radps: 0.05}}
)";

TEST(FlightComputerTest, StudyKeysSetTheDefaultAndAnEntryReplacesIt) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(std::string(kStudyHead) + R"(controllers:
  - {name: A, type: gtc}
  - {name: B, type: gtc, flight_computer: {rate_hz: 1000}}
  - {name: C, type: mod, flight_computer: {rate_hz: 0}}
)", "fc.yaml", &study)));
  EXPECT_EQ(study.controllers[0].flight_computer.rate_hz, 500.0);
  EXPECT_EQ(study.controllers[0].flight_computer.pose_delay_s, 0.004);
  EXPECT_EQ(study.controllers[0].flight_computer.noise_stddev[5], 0.05);
  EXPECT_EQ(study.controllers[1].flight_computer.rate_hz, 1000.0);
  EXPECT_EQ(study.controllers[1].flight_computer.pose_delay_s, 0.0);  // replaced whole, not merged
  EXPECT_FALSE(study.controllers[1].flight_computer.HasNoise());
  EXPECT_FALSE(study.controllers[2].flight_computer.IsDiscrete());
  // Each entry's resolved form carries the computer it runs on.
  EXPECT_THAT(study.resolved_yaml, HasSubstr("rate_hz: 1000"));
}

TEST(FlightComputerTest, BadKeysAreRefusedWithTheirPath) {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(std::string(kStudyHead) + "controllers:\n  - {name: A, type: gtc, flight_computer: "
                                           "{rate_hz: 100, noise: {z_m: -1}}}\n", "fc.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("fc.yaml:4: controllers[0].flight_computer.noise.z_m = -1. Violated constraint"));
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("name: fc\nflight_computer: {noise: {x_m: 0.01}}\n", "fc.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("flight_computer.rate_hz = 0. Violated constraint: rate_hz > 0 when"));
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("name: fc\nflight_computer: {rate_hz: 10, noise: {y_m: 0.01}}\n", "fc.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("y_m"));
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("name: fc\nmonte_carlo:\n  perturbations:\n    wind_u_mps: !Uniform {min: -1, max: 1}\n",
                                           "fc.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("no drag for it to act through"));
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("name: fc\ncases:\n  - {name: windy, gust_u_mps: 1, gust_duration_s: 0.1}\n",
                                           "fc.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("case windy sets a wind"));
  EXPECT_TRUE(IsOk(LoadStudyFromText("name: fc\ncases:\n  - {name: windy, gust_u_mps: 1, gust_duration_s: 0.1, "
                                     "drag_coefficient_Nspm: 0.1}\n", "fc.yaml", &study)));
}

// BDF's Newton matrix for a discrete loop leaves the controller's rows out (the held command does
// not depend on the state): BDF, dense and KLU, must still agree with a tight Adams run.
TEST(FlightComputerTest, BdfOnADiscreteLoopAgreesWithATightAdamsRun) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  const PerturbationDesign design(study.monte_carlo, 4, study.monte_carlo.seed);
  SolverOptions bdf = study.simulation.solver;
  bdf.method = IntegrationMethod::kBdf;
  bdf.max_order = 0;
  bdf.nonlinear_convergence_coefficient = 0.0;
  SolverOptions klu = bdf;
  klu.linear_solver = LinearSolverKind::kKlu;
  Simulator dense_sim(bdf), klu_sim(klu), tight(TightSolver());
  int contacts = 0;
  for (std::uint64_t i = 0; i < 4; ++i) {
    const Perturbation p = design.Draw(i);
    for (std::size_t k = 3; k < 6; ++k) {
      const ClosedLoop loop = MakeClosedLoop(study, k, p, i);
      const State x0 = MakeInitialState(study, k, p);
      const Outcome truth = tight.Run(loop, x0, study.simulation.max_time_s);
      for (Simulator* sim : {&dense_sim, &klu_sim}) {
        const Outcome o = sim->Run(loop, x0, study.simulation.max_time_s);
        ASSERT_EQ(o.kind, truth.kind) << i << " " << k << ": " << o.message;
        if (o.kind != OutcomeKind::kContact) continue;
        EXPECT_NEAR(o.state[kU], truth.state[kU], 1e-3) << i << " " << k;
        EXPECT_NEAR(o.time_s, truth.time_s, 1e-4) << i << " " << k;
        ++contacts;
      }
    }
  }
  EXPECT_GE(contacts, 8);
}

TEST(FlightComputerTest, SensitivitiesRefuseADiscreteComputerByName) {
  Study study;
  std::string error;
  Status status;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  ContactSensitivity result;
  EXPECT_FALSE(IsOk(status = ComputeContactSensitivity(study, 3, DefaultSensitivityParameters(), &result)));
  EXPECT_THAT(status.message, HasSubstr("GTC-500Hz runs on a discrete flight computer (flight_computer.rate_hz = 500)"));
  EXPECT_TRUE(IsOk(status = ComputeContactSensitivity(study, 0, DefaultSensitivityParameters(), &result)));
}

class CollectingSink : public BatchSink {
 public:
  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult> results) override {
    for (const RunResult& r : results) outcomes.push_back(r.outcome);
    return SinkVerdict::kContinue;
  }
  std::vector<Outcome> outcomes;
};

// The shipped wind and noise study: the same outcomes, bit for bit, on 1 and 2 threads and in
// blocks of 3 or 1024; and the noise and the wind change them.
TEST(FlightComputerTest, WindAndNoiseStudyIsTheSameOnAnyThreadCount) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/wind_noise.yaml", &study)));
  const PerturbationDesign design(study.monte_carlo, 12, study.monte_carlo.seed);
  auto draw = [&](std::uint64_t i) { return design.Draw(i); };
  CollectingSink one, two;
  BatchOptions options;
  options.sample_count = 12;
  options.control.threads = 1;
  options.control.block_size = 1024;
  RunBatch(study, draw, options, &one);
  options.control.threads = 2;
  options.control.block_size = 3;
  RunBatch(study, draw, options, &two);
  ASSERT_EQ(one.outcomes.size(), 12u * study.controllers.size());
  ASSERT_EQ(one.outcomes.size(), two.outcomes.size());
  for (std::size_t i = 0; i < one.outcomes.size(); ++i) {
    EXPECT_EQ(one.outcomes[i].kind, two.outcomes[i].kind) << i;
    EXPECT_EQ(one.outcomes[i].time_s, two.outcomes[i].time_s) << i;
    EXPECT_EQ(one.outcomes[i].state, two.outcomes[i].state) << i;
  }
  // Same GTC law continuous (controller 0) and on the flight computer (controller 3): different.
  const std::size_t variants = study.controllers.size();
  ASSERT_EQ(study.controllers[0].type, study.controllers[3].type);
  EXPECT_NE(one.outcomes[0].state[kU], one.outcomes[3].state[kU]);
  EXPECT_GT(one.outcomes[variants].steps, 0);
}

}  // namespace
}  // namespace perch
