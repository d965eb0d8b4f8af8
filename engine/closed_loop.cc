// The closed loop's command, derivative and Jacobian. The Jacobian's plant rows repeat
// engine/core/model.cc's derivative by hand; the controller's rows are central differences, since
// the Controller interface exposes Compute only.
#include "engine/closed_loop.h"

#include <algorithm>
#include <cmath>

#include "controllers/mixer.h"

namespace perch {

RotorSpeeds ClosedLoopCommand(const ClosedLoop& loop, double t_s, const State& state, ControlOutput* control) {
  *control = loop.controller->Compute(t_s, state, *loop.plan);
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

void ClosedLoopJacobian(const ClosedLoop& loop, double t_s, const State& state, StateMatrix* jacobian) {
  StateMatrix& J = *jacobian;
  for (auto& row : J) row.fill(0.0);
  const VehicleParams& p = loop.plant;
  const VehicleParams& n = loop.nominal;

  // Plant (engine/core/model.cc).
  const double c = p.thrust_coefficient_Ns2;
  double total_thrust_N = 0.0;
  for (std::size_t i = 0; i < 4; ++i) total_thrust_N += c * state[kRotor1 + i] * state[kRotor1 + i];
  const double sin_pitch = std::sin(state[kPitch]);
  const double cos_pitch = std::cos(state[kPitch]);
  J[kX][kU] = 1.0;
  J[kZ][kW] = 1.0;
  J[kPitch][kQ] = 1.0;
  J[kU][kPitch] = -total_thrust_N * cos_pitch / p.mass_kg;
  J[kW][kPitch] = -total_thrust_N * sin_pitch / p.mass_kg;
  for (std::size_t i = 0; i < 4; ++i) {
    const double dthrust = 2.0 * c * state[kRotor1 + i];  // dF_i / d omega_i
    J[kU][kRotor1 + i] = -dthrust * sin_pitch / p.mass_kg;
    J[kW][kRotor1 + i] = dthrust * cos_pitch / p.mass_kg;
    J[kQ][kRotor1 + i] = (i < 2 ? -1.0 : 1.0) * dthrust * p.arm_length_m / p.inertia_kgm2;
    J[kRotor1 + i][kRotor1 + i] = -p.motor_gain_per_s;
  }
  J[kU][kU] = -p.drag_coefficient_Nspm / p.mass_kg;
  J[kW][kW] = -p.drag_coefficient_Nspm / p.mass_kg;
  if (loop.IsDiscrete()) return;  // the held command: no controller rows

  // Controller: d(thrust, moment) / d(rigid-body state) by central differences.
  double dthrust_ds[6], dmoment_ds[6];
  for (std::size_t j = 0; j < 6; ++j) {
    const double h = 6.0554544523933395e-06 * std::max(1.0, std::abs(state[j]));  // cbrt(DBL_EPSILON)
    State plus = state, minus = state;
    plus[j] += h;
    minus[j] -= h;
    const ThrustMoment up = loop.controller->Compute(t_s, plus, *loop.plan).command;
    const ThrustMoment down = loop.controller->Compute(t_s, minus, *loop.plan).command;
    const double width = plus[j] - minus[j];
    dthrust_ds[j] = (up.thrust_N - down.thrust_N) / width;
    dmoment_ds[j] = (up.moment_Nm - down.moment_Nm) / width;
  }

  // Mixer (controllers/mixer.h, nominal vehicle) on the branch it takes, then the plant's motor
  // limits: a command clipped to [omega_min, omega_max] does not move with the state.
  const ThrustMoment command = loop.controller->Compute(t_s, state, *loop.plan).command;
  const MixerDerivative mixer = DifferentiateMix(loop.mixer, n, command);
  const double omega_lo = p.MinRotorSpeed(), omega_hi = p.MaxRotorSpeed();
  for (std::size_t rotor = 0; rotor < 4; ++rotor) {
    const double omega_cmd = mixer.speeds[rotor];
    const bool passes_clip = omega_cmd >= omega_lo && omega_cmd <= omega_hi;
    const double domega_dF = passes_clip ? mixer.dspeed_dforce_radps_per_N[rotor] : 0.0;
    for (std::size_t j = 0; j < 6; ++j) {
      const double dforce_ds =
          mixer.dforce_dthrust_per_N[rotor] * dthrust_ds[j] + mixer.dforce_dmoment_per_m[rotor] * dmoment_ds[j];
      J[kRotor1 + rotor][j] = p.motor_gain_per_s * domega_dF * dforce_ds;
    }
  }
}

}  // namespace perch
