// Tests for a controller's memory (controllers/controller.h) in the closed loop: continuous states
// integrated with the plant and discrete states advanced at ticks against their closed forms, the
// memory's start from the first measurement, the Jacobian's controller block against differences
// of the right-hand side, and the disturbance observer of controllers/tracking.h at its fixed point.
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "controllers/registry.h"
#include "controllers/tracking.h"
#include "engine/closed_loop.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

constexpr double kRate = 3.0;     // d(integral)/dt, per second
constexpr double kTau = 0.05;     // the filter's time constant, s

// GTC's command with a clock of its own that the command never reads, so the plant flies GTC's
// trajectory: an integral of the constant kRate started at the first measured U, and a first-order
// filter x' = (1 - x) / tau of a unit step from 0. Continuous, or discrete at `period_s`.
class ClockedLaw : public Controller {
 public:
  ClockedLaw(const Controller& law, double period_s) : law_(law), period_s_(period_s) {
    (period_s > 0.0 ? states_.discrete : states_.continuous) = {"integral_s", "filter_1"};
  }
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    return law_.Compute(t_s, state, plan);
  }
  const ControllerStates& States() const override { return states_; }
  ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                  const ControllerMemory& /*memory*/) const override {
    return law_.Compute(t_s, state, plan);
  }
  void InitialMemory(const State& measured, const Plan&, std::span<double> continuous,
                     std::span<double> discrete) const override {
    std::span<double> x = period_s_ > 0.0 ? discrete : continuous;
    x[0] = measured[kU];
    x[1] = 0.0;
  }
  void MemoryDerivative(double, const State&, const Plan&, const ControllerMemory& memory,
                        std::span<double> derivative) const override {
    derivative[0] = kRate;
    derivative[1] = (1.0 - memory.continuous[1]) / kTau;
  }
  void AdvanceDiscrete(double, const State&, const Plan&, const ControllerMemory& memory,
                       std::span<double> next) const override {
    next[0] = memory.discrete[0] + kRate * period_s_;
    const double decay = std::exp(-period_s_ / kTau);
    next[1] = decay * memory.discrete[1] + (1.0 - decay);
  }

 private:
  const Controller& law_;
  double period_s_;
  ControllerStates states_;
};

Study LoadOrDie(const std::string& yaml) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "memory.yaml", &study)));
  return study;
}

TEST(ControllerMemoryTest, ContinuousStatesIntegrateWithThePlantToTheirClosedForms) {
  const Study study = LoadOrDie("controllers: [{name: GTC, type: gtc}]\n");
  const ClockedLaw clocked(*study.controllers[0].controller, 0.0);
  ClosedLoop loop = MakeClosedLoop(study, 0, Perturbation{});
  const State initial = MakeInitialState(study, 0, Perturbation{});
  const Outcome plain = Simulator(study.simulation.solver).Run(loop, initial, study.simulation.max_time_s);
  loop.controller = &clocked;
  ASSERT_EQ(loop.StateLayout().size(), kStateSize + 2);
  const Outcome with_memory = Simulator(study.simulation.solver).Run(loop, initial, study.simulation.max_time_s);
  ASSERT_EQ(with_memory.kind, OutcomeKind::kContact);
  ASSERT_EQ(with_memory.controller_state.size(), 2u);
  const double t = with_memory.time_s;
  // CVODE's tolerances (rtol 1e-6, atol 1e-8) on states of order 1.
  EXPECT_NEAR(with_memory.controller_state[0], initial[kU] + kRate * t, 1e-5);
  EXPECT_NEAR(with_memory.controller_state[1], -std::expm1(-t / kTau), 1e-5);
  // The memory joins the error test, but the plant flies the same law.
  EXPECT_NEAR(with_memory.time_s, plain.time_s, 1e-5);
  EXPECT_NEAR(with_memory.state[kU], plain.state[kU], 1e-4);
}

TEST(ControllerMemoryTest, DiscreteStatesAdvanceOncePerTickToTheirClosedForms) {
  const Study study = LoadOrDie("flight_computer: {rate_hz: 500}\ncontrollers: [{name: GTC, type: gtc}]\n");
  const ClockedLaw clocked(*study.controllers[0].controller, 1.0 / 500.0);
  ClosedLoop loop = MakeClosedLoop(study, 0, Perturbation{});
  loop.controller = &clocked;
  ASSERT_EQ(loop.StateLayout().size(), kStateSize);  // discrete states are not integrated
  const State initial = MakeInitialState(study, 0, Perturbation{});
  std::vector<TraceRow> trace;
  const Outcome outcome =
      Simulator(study.simulation.solver).Run(loop, initial, study.simulation.max_time_s, &trace, 0.001);
  ASSERT_EQ(outcome.kind, OutcomeKind::kContact);
  ASSERT_EQ(outcome.controller_state.size(), 2u);
  // Ticks 0 .. K ran before contact (K = floor(500 t_c)), each advancing the states once: x_{K+1}.
  const double ticks = std::floor(outcome.time_s * 500.0) + 1.0;
  EXPECT_NEAR(outcome.controller_state[0], initial[kU] + kRate * ticks / 500.0, 1e-12);
  EXPECT_NEAR(outcome.controller_state[1], -std::expm1(-ticks / 500.0 / kTau), 1e-12);
  // Held between ticks: a trace row at t shows the states after the last tick at or before t.
  for (const TraceRow& row : trace) {
    ASSERT_EQ(row.controller_state.size(), 2u);
    const double row_ticks = std::floor(row.time_s * 500.0 + 1e-9) + 1.0;
    EXPECT_NEAR(row.controller_state[0], initial[kU] + kRate * row_ticks / 500.0, 1e-12) << row.time_s;
  }
}

// A type registered by this test whose law always keeps one discrete state (a sampled integrator of
// nothing), whatever computer it runs on.
class TickCounter : public Controller {
 public:
  TickCounter() { states_.discrete = {"ticks_1"}; }
  ControlOutput Compute(double, const State&, const Plan&) const override { return {}; }
  const ControllerStates& States() const override { return states_; }
  void AdvanceDiscrete(double, const State&, const Plan&, const ControllerMemory& memory,
                       std::span<double> next) const override {
    next[0] = memory.discrete[0] + 1.0;
  }

 private:
  ControllerStates states_;
};

std::unique_ptr<Controller> MakeTickCounter(const ControllerContext&, ConfigMap&) {
  return std::make_unique<TickCounter>();
}
PERCH_REGISTER_CONTROLLER("memory_test_tick_counter", MakeTickCounter);

TEST(ControllerMemoryTest, ALawWithDiscreteStatesOnTheContinuousComputerIsRefused) {
  Study study;
  const Status refused = LoadStudyFromText("controllers: [{name: T, type: memory_test_tick_counter}]\n", "memory.yaml",
                                           &study);
  EXPECT_EQ(refused.code, StatusCode::kBadInput);
  EXPECT_NE(refused.message.find("memory.yaml:1"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("keeps 1 discrete state(s) (ticks_1), which advance at a flight computer's ticks. "
                                 "Violated constraint: flight_computer.rate_hz > 0 for this entry"),
            std::string::npos)
      << refused.message;
  EXPECT_TRUE(IsOk(LoadStudyFromText(
      "controllers: [{name: T, type: memory_test_tick_counter, flight_computer: {rate_hz: 500}}]\n", "memory.yaml",
      &study)));
}

// The observer takes the form of its own entry's computer: continuous states on the continuous one,
// their discretisation on a discrete one.
TEST(ControllerMemoryTest, TheObserverTakesTheFormOfItsEntrysFlightComputer) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(
      "controllers: [{name: G, type: gtc, disturbance_observer_radps: 10, flight_computer: {rate_hz: 500}},\n"
      "              {name: H, type: gtc, disturbance_observer_radps: 10}]\n",
      "memory.yaml", &study)));
  EXPECT_EQ(study.controllers[0].controller->States().discrete.size(), 2u);
  EXPECT_TRUE(study.controllers[0].controller->States().continuous.empty());
  EXPECT_EQ(study.controllers[1].controller->States().continuous.size(), 2u);
  EXPECT_TRUE(study.controllers[1].controller->States().discrete.empty());
}

// The observer's fixed point at a constant measured state: xi* = -(L m v + F b3 - m g e_z), where
// the estimate d_hat = xi + L m v is the force the nominal model does not explain at zero
// acceleration, -F b3 + m g e_z; the continuous derivative vanishes and a tick leaves it.
TEST(ControllerMemoryTest, TheDisturbanceObserverRestsOnTheUnexplainedForce) {
  const VehicleParams v;
  TrackingOptions options;
  options.disturbance_observer_radps = 12.0;
  const TrackingController continuous(options, ReferenceIndexing::kTime, v, 0.0);
  const TrackingController discrete(options, ReferenceIndexing::kTime, v, 0.002);
  State measured{};
  measured[kU] = 1.3;
  measured[kW] = -0.4;
  measured[kPitch] = 0.6;
  for (std::size_t i = 0; i < 4; ++i) measured[kRotor1 + i] = 1500.0 + 40.0 * static_cast<double>(i);
  double thrust = 0.0;
  for (std::size_t i = 0; i < 4; ++i) thrust += v.thrust_coefficient_Ns2 * measured[kRotor1 + i] * measured[kRotor1 + i];
  const double L = options.disturbance_observer_radps, m = v.mass_kg;
  const double dx = thrust * std::sin(measured[kPitch]);
  const double dz = -thrust * std::cos(measured[kPitch]) + m * v.gravity_mps2;
  const std::vector<double> rest = {dx - L * m * measured[kU], dz - L * m * measured[kW]};
  Plan plan;
  ASSERT_TRUE(IsOk(Plan::Build(v, PlanOptions{}, &plan)));
  std::vector<double> derivative(2), next(2);
  continuous.MemoryDerivative(0.1, measured, plan, {rest, {}}, derivative);
  EXPECT_NEAR(derivative[0], 0.0, 1e-12);
  EXPECT_NEAR(derivative[1], 0.0, 1e-12);
  discrete.AdvanceDiscrete(0.1, measured, plan, {{}, rest}, next);
  EXPECT_NEAR(next[0], rest[0], 1e-12);
  EXPECT_NEAR(next[1], rest[1], 1e-12);
  const DisturbanceEstimate estimate = continuous.Estimate(measured, rest);
  EXPECT_NEAR(estimate.x_N, dx, 1e-12);
  EXPECT_NEAR(estimate.z_N, dz, 1e-12);
  // Away from it, xi relaxes at rate L: d(xi)/dt = -L (xi - xi*).
  const std::vector<double> off = {rest[0] + 0.5, rest[1] - 0.25};
  continuous.MemoryDerivative(0.1, measured, plan, {off, {}}, derivative);
  EXPECT_NEAR(derivative[0], -L * 0.5, 1e-9);
  EXPECT_NEAR(derivative[1], L * 0.25, 1e-9);
  // It starts at d_hat = 0; the law then commands what it would without the observer.
  std::vector<double> start(2);
  continuous.InitialMemory(measured, plan, start, {});
  const DisturbanceEstimate zero = continuous.Estimate(measured, start);
  EXPECT_EQ(zero.x_N, 0.0);
  EXPECT_EQ(zero.z_N, 0.0);
  const ControlOutput with = continuous.ComputeWithMemory(0.1, measured, plan, {start, {}});
  const ControlOutput without = continuous.Compute(0.1, measured, plan);
  EXPECT_EQ(with.command.thrust_N, without.command.thrust_N);
  EXPECT_EQ(with.command.moment_Nm, without.command.moment_Nm);
}

// Regression: a law without memory run after one with continuous states on the same simulator got
// the earlier run's initial memory copied past the end of its ten-entry vector (a heap overflow,
// which the sanitizer build reports). Each run must equal the same run on a fresh simulator.
TEST(ControllerMemoryTest, ASimulatorAlternatesLawsWithAndWithoutMemory) {
  const Study study = LoadOrDie("controllers: [{name: D, type: gtc, disturbance_observer_radps: 20},\n"
                                "              {name: G, type: gtc}, {name: M, type: mod, disturbance_observer_radps: 5}]\n");
  Simulator shared(study.simulation.solver);
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < study.controllers.size(); ++k) {
      Perturbation p{};
      p[static_cast<std::size_t>(PerturbationTarget::kU0)] = 0.05 * round;
      const ClosedLoop loop = MakeClosedLoop(study, k, p);
      const State initial = MakeInitialState(study, k, p);
      const Outcome reused = shared.Run(loop, initial, study.simulation.max_time_s);
      const Outcome fresh = Simulator(study.simulation.solver).Run(loop, initial, study.simulation.max_time_s);
      EXPECT_EQ(reused.time_s, fresh.time_s) << study.controllers[k].name << " round " << round;
      EXPECT_EQ(reused.state, fresh.state) << study.controllers[k].name;
      EXPECT_EQ(reused.controller_state, fresh.controller_state) << study.controllers[k].name;
      EXPECT_EQ(reused.controller_state.size(), k == 1 ? 0u : 2u);
    }
  }
}

// The Jacobian of the wide vector (plant, then the observer's states) against central differences
// of the wide right-hand side, on states of a simulated run with drag in a wind.
TEST(ControllerMemoryTest, TheWideJacobianAgreesWithDifferencesOfTheRightHandSide) {
  const Study study = LoadOrDie("controllers: [{name: G, type: gtc, disturbance_observer_radps: 15},\n"
                                "              {name: M, type: mod, disturbance_observer_radps: 15}]\n");
  Perturbation windy{};
  windy[static_cast<std::size_t>(PerturbationTarget::kDrag)] = 0.05;
  windy[static_cast<std::size_t>(PerturbationTarget::kWindU)] = 0.7;
  windy[static_cast<std::size_t>(PerturbationTarget::kU0)] = 0.2;
  Simulator simulator(study.simulation.solver);
  int checked = 0;
  for (std::size_t controller = 0; controller < 2; ++controller) {
    const ClosedLoop loop = MakeClosedLoop(study, controller, windy);
    const std::size_t n = loop.StateLayout().size();
    ASSERT_EQ(n, kStateSize + 2);
    std::vector<TraceRow> trace;
    simulator.Run(loop, MakeInitialState(study, controller, windy), study.simulation.max_time_s, &trace, 0.02);
    for (const TraceRow& row : trace) {
      bool near_kink = row.control.reference.time_s < 0.01 || row.control.reference.time_s > study.plan.duration_s() - 0.01;
      for (double omega : row.rotor_command_radps) {
        near_kink |= omega < loop.plant.MinRotorSpeed() + 1.0 || omega > loop.plant.MaxRotorSpeed() - 1.0;
      }
      if (near_kink) continue;
      std::vector<double> y(row.state.begin(), row.state.end());
      y.insert(y.end(), row.controller_state.begin(), row.controller_state.end());
      std::vector<double> J(n * n), up(n), down(n);
      ClosedLoopJacobian(loop, row.time_s, y, HeldTick{}, J);
      for (std::size_t col = 0; col < n; ++col) {
        const double h = 1e-5 * std::max(1.0, std::abs(y[col]));
        std::vector<double> plus = y, minus = y;
        plus[col] += h;
        minus[col] -= h;
        ClosedLoopDerivative(loop, row.time_s, plus, up);
        ClosedLoopDerivative(loop, row.time_s, minus, down);
        for (std::size_t r = 0; r < n; ++r) {
          const double numeric = (up[r] - down[r]) / (plus[col] - minus[col]);
          if (!ClosedLoopJacobianPattern(loop.StateLayout(), r, col)) {
            EXPECT_EQ(J[r * n + col], 0.0) << r << "," << col;
            EXPECT_EQ(numeric, 0.0) << "pattern misses " << r << "," << col;
            continue;
          }
          EXPECT_NEAR(J[r * n + col], numeric, 1e-6 + 1e-5 * std::abs(numeric))
              << study.controllers[controller].name << " t = " << row.time_s << " entry " << r << "," << col;
        }
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

// The wide loop on BDF with the analytic (dense and KLU) Jacobian agrees with Adams' run.
TEST(ControllerMemoryTest, BdfWithTheWideJacobianAgreesWithAdams) {
  const std::string controllers = "controllers: [{name: G, type: gtc, disturbance_observer_radps: 15}]\n";
  const Study adams = LoadOrDie(controllers);
  const Outcome reference = Simulator(adams.simulation.solver)
                                .Run(MakeClosedLoop(adams, 0, Perturbation{}), MakeInitialState(adams, 0, Perturbation{}),
                                     adams.simulation.max_time_s);
  for (const char* solver : {"dense", "klu"}) {
    const Study bdf = LoadOrDie(std::string("simulation: {solver: {method: bdf, linear_solver: ") + solver + "}}\n" +
                                controllers);
    const Outcome outcome = Simulator(bdf.simulation.solver)
                                .Run(MakeClosedLoop(bdf, 0, Perturbation{}), MakeInitialState(bdf, 0, Perturbation{}),
                                     bdf.simulation.max_time_s);
    ASSERT_EQ(outcome.kind, OutcomeKind::kContact) << solver;
    EXPECT_NEAR(outcome.time_s, reference.time_s, 1e-4) << solver;
    EXPECT_NEAR(outcome.state[kU], reference.state[kU], 1e-3) << solver;
    EXPECT_NEAR(outcome.controller_state[0], reference.controller_state[0], 1e-3) << solver;
  }
}

}  // namespace
}  // namespace perch
