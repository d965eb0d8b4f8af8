#include "engine/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <numbers>

#include "engine/core/ode_integration.h"
#include "engine/core/format.h"
#include "engine/simulator.h"

namespace perch {
namespace {

// A continuous loop's controller memory at t = 0 from `initial` into (*y0)[kStateSize..], and its
// derivative d(memory)/d(initial state) by central differences (row-major, memory x kStateSize).
std::vector<double> InitialMemoryJacobian(const ClosedLoop& base, const State& initial, std::vector<double>* y0) {
  const std::size_t size = base.StateLayout().controller_size;
  if (size == 0) return {};
  const Controller& law = *base.controller;
  std::vector<double> memory(size), up(size), down(size), jacobian(size * kStateSize);
  law.InitialMemory(initial, *base.plan, memory, {});
  std::copy(memory.begin(), memory.end(), y0->begin() + kStateSize);
  for (std::size_t j = 0; j < kStateSize; ++j) {
    const double h = DifferenceStep(initial[j]);
    State plus = initial, minus = initial;
    plus[j] += h;
    minus[j] -= h;
    law.InitialMemory(plus, *base.plan, up, {});
    law.InitialMemory(minus, *base.plan, down, {});
    for (std::size_t i = 0; i < size; ++i) jacobian[i * kStateSize + j] = (up[i] - down[i]) / (plus[j] - minus[j]);
  }
  return jacobian;
}

// The closed loop's forward-sensitivity problem at the nominal point. p holds one entry per
// perturbation target (the dispersions, zero at the nominal point), so the right-hand side sees
// plant = PerturbedPlant(nominal, p), exactly as a dispersed sample does. The problem refers to
// `base`, which must outlive it.
SensitivityProblem MakeSensitivityProblem(const Study& study, const ClosedLoop& base, const State& initial,
                                          const std::vector<PerturbationTarget>& parameters) {
  SensitivityProblem problem;
  const std::size_t n = base.StateLayout().size();
  problem.n = n;
  problem.rhs = [&base, n](double t, const double* y, const double* p, double* dydt) {
    Perturbation d;
    for (std::size_t i = 0; i < kPerturbationCount; ++i) d[i] = p[i];
    ClosedLoop loop = base;
    loop.plant = PerturbedPlant(base.nominal, d);
    loop.wind = PerturbedWind(d);
    if (n > kStateSize) {  // a controller's continuous states ride along (engine/closed_loop.h)
      ClosedLoopDerivative(loop, t, std::span<const double>(y, n), std::span<double>(dydt, n));
      return 0;
    }
    State state, derivative;
    for (std::size_t i = 0; i < kStateSize; ++i) state[i] = y[i];
    ClosedLoopDerivative(loop, t, state, &derivative);
    for (std::size_t i = 0; i < kStateSize; ++i) dydt[i] = derivative[i];
    return 0;
  };
  problem.y0.assign(initial.begin(), initial.end());
  problem.y0.resize(n, 0.0);
  const std::vector<double> memory_jacobian = InitialMemoryJacobian(base, initial, &problem.y0);
  problem.p.assign(kPerturbationCount, 0.0);
  // Scales for CVODES' difference quotients: a typical size of each parameter.
  problem.pbar.assign(kPerturbationCount, 1.0);
  problem.pbar[static_cast<std::size_t>(PerturbationTarget::kMass)] = study.vehicle.mass_kg;
  problem.pbar[static_cast<std::size_t>(PerturbationTarget::kInertia)] = study.vehicle.inertia_kgm2;
  problem.pbar[static_cast<std::size_t>(PerturbationTarget::kMotorGain)] = study.vehicle.motor_gain_per_s;
  problem.pbar[static_cast<std::size_t>(PerturbationTarget::kThrustCoefficient)] = study.vehicle.thrust_coefficient_Ns2;
  for (PerturbationTarget target : parameters) {
    problem.plist.push_back(static_cast<int>(target));
    // Initial-state targets start with a unit sensitivity in their component; plant parameters
    // and the rotor-speed error start at zero (the rotor error: unit in all four rotor speeds).
    std::vector<double> s0(kStateSize, 0.0);
    switch (target) {
      case PerturbationTarget::kX0: s0[kX] = 1.0; break;
      case PerturbationTarget::kZ0: s0[kZ] = 1.0; break;
      case PerturbationTarget::kPitch0: s0[kPitch] = 1.0; break;
      case PerturbationTarget::kU0: s0[kU] = 1.0; break;
      case PerturbationTarget::kW0: s0[kW] = 1.0; break;
      case PerturbationTarget::kQ0: s0[kQ] = 1.0; break;
      case PerturbationTarget::kRotorSpeed0:
        for (std::size_t i = 0; i < 4; ++i) s0[kRotor1 + i] = 1.0;
        break;
      default: break;
    }
    // The controller's continuous states start from the initial state (Controller::InitialMemory):
    // their sensitivity is d(memory)/d(state) s0. Plant parameters do not move them (the law uses
    // the nominal vehicle).
    for (std::size_t i = kStateSize; i < n; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < kStateSize; ++j) sum += memory_jacobian[(i - kStateSize) * kStateSize + j] * s0[j];
      s0.push_back(sum);
    }
    problem.yS0.push_back(s0);
  }
  problem.event = [&base](double, const double* y) { return y[kX] + base.mechanism_offset_m - base.wall_x_m; };
  problem.t_max = study.simulation.max_time_s;
  return problem;
}

// The contact quantities' total derivatives from the fixed-time sensitivities at the event: the
// event moves with each parameter (g = x + offset - wall, dg/dy = e_x).
std::vector<ContactValues> ContactColumns(const SensitivityProblem& problem, const SensitivityResult& s,
                                          std::size_t parameter_count) {
  std::vector<double> f(problem.n);
  problem.rhs(s.t_end, s.y.data(), problem.p.data(), f.data());
  std::vector<ContactValues> columns;
  for (std::size_t k = 0; k < parameter_count; ++k) {
    const std::vector<double>& sk = s.yS[k];
    const double dt = -sk[kX] / f[kX];
    ContactValues column;
    const std::size_t rows[5] = {kU, kW, kPitch, kQ, kZ};
    for (std::size_t r = 0; r < 5; ++r) column[r] = sk[rows[r]] + f[rows[r]] * dt;
    column[static_cast<std::size_t>(ContactQuantity::kTime)] = dt;
    columns.push_back(column);
  }
  return columns;
}

// Kinks: the share of the nominal run's trace whose command touches a rotor limit.
double SaturatedFraction(const Study& study, const ClosedLoop& base, const State& initial) {
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  simulator.Run(base, initial, study.simulation.max_time_s, &trace, 0.0005);
  std::size_t saturated = 0;
  const double lo = base.plant.MinRotorSpeed(), hi = base.plant.MaxRotorSpeed();
  for (const TraceRow& row : trace) {
    bool any = false;
    for (double w : row.rotor_command_radps) any = any || w <= lo + 1e-12 || w >= hi - 1e-12;
    saturated += any ? 1 : 0;
  }
  return trace.empty() ? 0.0 : static_cast<double>(saturated) / trace.size();
}

}  // namespace

std::vector<PerturbationTarget> DefaultSensitivityParameters() {
  return {PerturbationTarget::kU0,   PerturbationTarget::kW0,      PerturbationTarget::kZ0,
          PerturbationTarget::kPitch0, PerturbationTarget::kMass,  PerturbationTarget::kInertia,
          PerturbationTarget::kMotorGain, PerturbationTarget::kThrustCoefficient};
}

ContactValues MarginGradient(Criterion c, const ContactValues& y, double target_z_m) {
  auto sign = [](double v) { return v >= 0.0 ? 1.0 : -1.0; };
  ContactValues g{};
  switch (c) {
    case Criterion::kMinNormalSpeed: g[0] = 1; break;
    case Criterion::kMaxNormalSpeed: g[0] = -1; break;
    case Criterion::kTangentialSpeed: g[1] = -sign(y[1]); break;
    case Criterion::kPitch: g[2] = -sign(y[2] - std::numbers::pi / 2); break;
    case Criterion::kPitchRate: g[3] = -sign(y[3]); break;
    case Criterion::kHeight: g[4] = -sign(y[4] - target_z_m); break;
    case Criterion::kContactTime: g[5] = -1; break;
    case Criterion::kCount: break;
  }
  return g;
}

Status ComputeContactSensitivity(const Study& study, std::size_t controller_index,
                                 const std::vector<PerturbationTarget>& parameters, ContactSensitivity* result) {
  const ClosedLoop base = MakeClosedLoop(study, controller_index, Perturbation{});
  const State initial = MakeInitialState(study, controller_index, Perturbation{});
  result->controller = study.controllers.at(controller_index).name;
  if (base.IsDiscrete()) {
    // The held command jumps at every tick: the flow is not differentiable in the initial state
    // across a tick whose time does not move with it, and noise makes the run random.
    return Status::BadInput(result->controller + " runs on a discrete flight computer (flight_computer.rate_hz = " +
                            FormatDouble(base.flight_computer->rate_hz) +
                            "): sensitivities need the continuous one (rate_hz: 0)");
  }
  result->parameters = parameters;
  const SensitivityProblem problem = MakeSensitivityProblem(study, base, initial, parameters);
  OdeOptions options;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-12;
  options.stiff = false;
  SensitivityResult s;
  if (Status integrated = IntegrateWithSensitivities(problem, options, &s); !integrated.ok()) return integrated;
  if (!s.event_found) {
    return Status::Failure("the nominal run of " + result->controller +
                           " does not reach the wall: no contact sensitivities");
  }
  Outcome& nominal = result->nominal;
  nominal.kind = OutcomeKind::kContact;
  nominal.time_s = s.t_end;
  for (std::size_t i = 0; i < kStateSize; ++i) nominal.state[i] = s.y[i];
  nominal.controller_state.assign(s.y.begin() + kStateSize, s.y.end());
  nominal.steps = s.steps;
  result->columns = ContactColumns(problem, s, parameters.size());
  result->saturated_fraction = SaturatedFraction(study, base, initial);
  result->rotor_saturation = result->saturated_fraction > 0.0;
  return Status::Ok();
}

}  // namespace perch
