#include "engine/core/model.h"

#include <algorithm>
#include <cmath>

namespace perch {

std::array<double, 4> RotorThrusts(const VehicleParams& plant, const State& state) {
  std::array<double, 4> thrust_N;
  for (std::size_t i = 0; i < 4; ++i) {
    const double omega = state[kRotor1 + i];
    thrust_N[i] = plant.thrust_coefficient_Ns2 * omega * omega;
  }
  return thrust_N;
}

RotorSpeeds ClipRotorCommand(const VehicleParams& plant, const RotorSpeeds& command_radps) {
  const double lo = plant.MinRotorSpeed();
  const double hi = plant.MaxRotorSpeed();
  RotorSpeeds clipped;
  for (std::size_t i = 0; i < 4; ++i) clipped[i] = std::clamp(command_radps[i], lo, hi);
  return clipped;
}

void StateDerivative(const VehicleParams& plant, const State& state, const RotorSpeeds& command_radps,
                     State* derivative, const AirVelocity& air) {
  const std::array<double, 4> f = RotorThrusts(plant, state);
  const double total_thrust_N = f[0] + f[1] + f[2] + f[3];
  const double moment_Nm = (f[2] + f[3] - f[0] - f[1]) * plant.arm_length_m;
  const double sin_pitch = std::sin(state[kPitch]);
  const double cos_pitch = std::cos(state[kPitch]);

  State& d = *derivative;
  d[kX] = state[kU];
  d[kZ] = state[kW];
  d[kPitch] = state[kQ];
  d[kU] = -total_thrust_N * sin_pitch / plant.mass_kg;
  d[kW] = total_thrust_N * cos_pitch / plant.mass_kg - plant.gravity_mps2;
  d[kQ] = moment_Nm / plant.inertia_kgm2;
  if (plant.drag_coefficient_Nspm != 0.0) {
    d[kU] -= plant.drag_coefficient_Nspm * (state[kU] - air.u_mps) / plant.mass_kg;
    d[kW] -= plant.drag_coefficient_Nspm * (state[kW] - air.w_mps) / plant.mass_kg;
  }
  const RotorSpeeds command = ClipRotorCommand(plant, command_radps);
  for (std::size_t i = 0; i < 4; ++i) {
    d[kRotor1 + i] = plant.motor_gain_per_s * (command[i] - state[kRotor1 + i]);
  }
}

}  // namespace perch
