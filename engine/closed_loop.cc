// The closed loop's command, derivative and Jacobian. The Jacobian's plant rows repeat
// engine/core/model.cc's derivative by hand; the controller's part is central differences, since
// the Controller interface exposes its command and its states' derivative only.
#include "engine/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "controllers/mixer.h"

namespace perch {

namespace {

// A law without memory is asked through Compute, so its loop runs exactly as before laws had states.
ControlOutput ControlAt(const ClosedLoop& loop, double t_s, const State& state, const ControllerMemory& memory) {
  if (memory.continuous.empty() && memory.discrete.empty()) return loop.controller->Compute(t_s, state, *loop.plan);
  return loop.controller->ComputeWithMemory(t_s, state, *loop.plan, memory);
}

State PlantPart(std::span<const double> y) {
  State state;
  for (std::size_t i = 0; i < kStateSize; ++i) state[i] = y[i];
  return state;
}

}  // namespace

double DifferenceStep(double value) { return 6.0554544523933395e-06 * std::max(1.0, std::abs(value)); }

RotorSpeeds ClosedLoopCommand(const ClosedLoop& loop, double t_s, const State& state, ControlOutput* control,
                              const ControllerMemory& memory) {
  *control = ControlAt(loop, t_s, state, memory);
  return MixToRotorSpeeds(loop.mixer, loop.nominal, control->command);
}

RotorSpeeds InitialRotorSpeeds(MixerKind mixer, const VehicleParams& nominal, const Plan& plan, InitialRotors rotors) {
  if (rotors == InitialRotors::kHover) {
    const double hover = nominal.HoverRotorSpeed();
    return {hover, hover, hover, hover};
  }
  const ReferencePoint& start = plan.start();
  return MixToRotorSpeeds(mixer, nominal, {start.thrust_N, nominal.inertia_kgm2 * start.pitch_accel_radps2});
}

void ClosedLoopDerivative(const ClosedLoop& loop, double t_s, const State& state, State* derivative) {
  ControlOutput control;
  StateDerivative(loop.plant, state, ClosedLoopCommand(loop, t_s, state, &control), derivative, loop.wind.At(t_s));
}

void ClosedLoopDerivative(const ClosedLoop& loop, double t_s, std::span<const double> y, std::span<double> dy,
                          const RotorSpeeds* held_command, const HeldTick& hold) {
  const State state = PlantPart(y);
  const ControllerMemory memory{y.subspan(kStateSize), hold.discrete};
  ControlOutput control;
  const RotorSpeeds command = held_command != nullptr ? *held_command : ClosedLoopCommand(loop, t_s, state, &control, memory);
  State plant;
  StateDerivative(loop.plant, state, command, &plant, loop.wind.At(t_s));
  std::copy(plant.begin(), plant.end(), dy.begin());
  if (y.size() > kStateSize) {
    loop.controller->MemoryDerivative(t_s, hold.measured != nullptr ? *hold.measured : state, *loop.plan, memory,
                                      dy.subspan(kStateSize));
  }
}

bool ClosedLoopJacobianPattern(std::size_t row, std::size_t column) {
  if (row == column) return true;
  switch (row) {
    case kX: return column == kU;
    case kZ: return column == kW;
    case kPitch: return column == kQ;
    case kU:
    case kW: return column == kPitch || column >= kRotor1;
    case kQ: return column >= kRotor1;
    default: return column <= kQ;  // a rotor: the controller sees the rigid-body state only
  }
}

bool ClosedLoopJacobianPattern(const ClosedLoopStateLayout& layout, std::size_t row, std::size_t column) {
  const std::size_t controller = layout.controller_offset();
  if (row >= controller) return true;  // the controller's states: any entry may move them
  if (column >= controller) return row >= kRotor1;  // through the command only
  return ClosedLoopJacobianPattern(row, column);
}

namespace {

// The plant's rows (engine/core/model.cc) into J(row, column).
template <class Entry>
void PlantRows(const VehicleParams& p, const State& state, Entry J) {
  const double c = p.thrust_coefficient_Ns2;
  double total_thrust_N = 0.0;
  for (std::size_t i = 0; i < 4; ++i) total_thrust_N += c * state[kRotor1 + i] * state[kRotor1 + i];
  const double sin_pitch = std::sin(state[kPitch]);
  const double cos_pitch = std::cos(state[kPitch]);
  J(kX, kU) = 1.0;
  J(kZ, kW) = 1.0;
  J(kPitch, kQ) = 1.0;
  J(kU, kPitch) = -total_thrust_N * cos_pitch / p.mass_kg;
  J(kW, kPitch) = -total_thrust_N * sin_pitch / p.mass_kg;
  for (std::size_t i = 0; i < 4; ++i) {
    const double dthrust = 2.0 * c * state[kRotor1 + i];  // dF_i / d omega_i
    J(kU, kRotor1 + i) = -dthrust * sin_pitch / p.mass_kg;
    J(kW, kRotor1 + i) = dthrust * cos_pitch / p.mass_kg;
    J(kQ, kRotor1 + i) = (i < 2 ? -1.0 : 1.0) * dthrust * p.arm_length_m / p.inertia_kgm2;
    J(kRotor1 + i, kRotor1 + i) = -p.motor_gain_per_s;
  }
  J(kU, kU) = -p.drag_coefficient_Nspm / p.mass_kg;
  J(kW, kW) = -p.drag_coefficient_Nspm / p.mass_kg;
}

// The rotor rows' controller part: d(thrust, moment) / d(rigid-body state, then the controller's
// continuous states) by central differences, through the mixer (controllers/mixer.h, nominal
// vehicle) on the branch it takes and the plant's motor limits (a command clipped to
// [omega_min, omega_max] does not move with the state). Column j < 6 is state entry j; column
// 6 + i is continuous state i, written to J(rotor, kStateSize + i).
template <class Entry>
void CommandRows(const ClosedLoop& loop, double t_s, const State& state, const ControllerMemory& memory, Entry J) {
  const VehicleParams& p = loop.plant;
  const MixerDerivative mixer = DifferentiateMix(loop.mixer, loop.nominal, ControlAt(loop, t_s, state, memory).command);
  double domega_dF[4];
  for (std::size_t rotor = 0; rotor < 4; ++rotor) {
    const double omega_cmd = mixer.speeds[rotor];
    const bool passes_clip = omega_cmd >= p.MinRotorSpeed() && omega_cmd <= p.MaxRotorSpeed();
    domega_dF[rotor] = passes_clip ? mixer.dspeed_dforce_radps_per_N[rotor] : 0.0;
  }
  // Each entry the command reads is varied in place and restored.
  State varied_state = state;
  std::vector<double> varied_memory(memory.continuous.begin(), memory.continuous.end());
  for (std::size_t j = 0; j < 6 + varied_memory.size(); ++j) {
    double& value = j < 6 ? varied_state[j] : varied_memory[j - 6];
    const double base = value, h = DifferenceStep(base);
    value = base + h;
    const double upper = value;
    const ThrustMoment up = ControlAt(loop, t_s, varied_state, {varied_memory, memory.discrete}).command;
    value = base - h;
    const double width = upper - value;
    const ThrustMoment down = ControlAt(loop, t_s, varied_state, {varied_memory, memory.discrete}).command;
    value = base;
    const double dthrust = (up.thrust_N - down.thrust_N) / width;
    const double dmoment = (up.moment_Nm - down.moment_Nm) / width;
    const std::size_t column = j < 6 ? j : std::size_t{kStateSize} + (j - 6);
    for (std::size_t rotor = 0; rotor < 4; ++rotor) {
      const double dforce = mixer.dforce_dthrust_per_N[rotor] * dthrust + mixer.dforce_dmoment_per_m[rotor] * dmoment;
      J(kRotor1 + rotor, column) = p.motor_gain_per_s * domega_dF[rotor] * dforce;
    }
  }
}

}  // namespace

void ClosedLoopJacobian(const ClosedLoop& loop, double t_s, const State& state, StateMatrix* jacobian) {
  StateMatrix& J = *jacobian;
  for (auto& row : J) row.fill(0.0);
  auto entry = [&J](std::size_t row, std::size_t column) -> double& { return J[row][column]; };
  PlantRows(loop.plant, state, entry);
  if (loop.IsDiscrete()) return;  // the held command: no controller rows
  CommandRows(loop, t_s, state, ControllerMemory{}, entry);
}

void ClosedLoopJacobian(const ClosedLoop& loop, double t_s, std::span<const double> y, const HeldTick& hold,
                        std::span<double> jacobian) {
  const std::size_t n = y.size();
  std::fill(jacobian.begin(), jacobian.end(), 0.0);
  auto entry = [&jacobian, n](std::size_t row, std::size_t column) -> double& { return jacobian[row * n + column]; };
  const State state = PlantPart(y);
  PlantRows(loop.plant, state, entry);
  const ControllerMemory memory{y.subspan(kStateSize), hold.discrete};
  if (hold.measured == nullptr) CommandRows(loop, t_s, state, memory, entry);
  if (n == kStateSize) return;
  // The controller's rows: its states' derivative against every entry it reads (a discrete loop's
  // controller reads the held measurement, not y's plant part).
  std::vector<double> varied(y.begin(), y.end()), up(n - kStateSize), down(n - kStateSize);
  auto derivative = [&](std::span<double> out) {
    const std::span<const double> v(varied);
    const State measured = hold.measured != nullptr ? *hold.measured : PlantPart(v);
    loop.controller->MemoryDerivative(t_s, measured, *loop.plan, {v.subspan(kStateSize), hold.discrete}, out);
  };
  for (std::size_t column = hold.measured == nullptr ? std::size_t{0} : std::size_t{kStateSize}; column < n; ++column) {
    const double h = DifferenceStep(y[column]);
    varied[column] = y[column] + h;
    const double upper = varied[column];
    derivative(up);
    varied[column] = y[column] - h;
    const double width = upper - varied[column];
    derivative(down);
    varied[column] = y[column];
    for (std::size_t i = 0; i < up.size(); ++i) entry(kStateSize + i, column) = (up[i] - down[i]) / width;
  }
}

}  // namespace perch
