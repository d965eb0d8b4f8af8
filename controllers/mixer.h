// From (total thrust, pitch moment) to the four rotor speed commands, within the rotors' thrust
// limits, using the nominal vehicle (a real mixer does not know a dispersed plant), and the
// derivative of those commands with respect to (thrust, moment) on the branch the mixing takes.
#pragma once

#include <array>
#include <cstddef>

#include "controllers/controller.h"
#include "engine/core/model.h"
#include "engine/core/vehicle.h"

namespace perch {

// Per rotor: F_nose = T/4 + M/(4L), F_tail = T/4 - M/(4L). When a rotor would leave
// [F_min, F_max], the moment is kept and the collective thrust shifted (attitude first: at contact
// the pitch matters more than the height); if even the moment alone does not fit, it is clipped to
// the largest available. Returns omega_cmd = sqrt(F / C_F) per rotor (rotors 1, 2 tail; 3, 4 nose).
RotorSpeeds MixToRotorSpeeds(const VehicleParams& nominal, const ThrustMoment& command);

// d omega_cmd_i / d(T, M) of MixToRotorSpeeds at one command, kept as its two chain-rule factors,
// omega_i = omega(F_i) and F_i = F_i(T, M), so that a caller chaining further derivatives
// (the simulator's Jacobian) multiplies in one fixed order. At a kink (a clamp of the
// differential, of the collective, or a rotor force at zero) the one-sided derivative of the
// branch the mixing takes is given: a clamped quantity does not move with its input.
struct MixerDerivative {
  RotorSpeeds speeds{};  // MixToRotorSpeeds(nominal, command), bit for bit
  // dF_i / dT, the same for every rotor: 1/4 while the collective is free, 0 when it is shifted.
  double dforce_dthrust_per_N = 0.0;
  // dF_i / dM (1/m): +-1/(4L) plus the collective's shift that keeps a saturated pair at its limit.
  std::array<double, 4> dforce_dmoment_per_m{};
  // d omega_i / dF_i = 1 / (2 C_F omega_i) (rad/s per N); 0 for a rotor commanded to F_i <= 0.
  std::array<double, 4> dspeed_dforce_radps_per_N{};

  double SpeedByThrust(std::size_t rotor) const { return dspeed_dforce_radps_per_N[rotor] * dforce_dthrust_per_N; }
  double SpeedByMoment(std::size_t rotor) const {
    return dspeed_dforce_radps_per_N[rotor] * dforce_dmoment_per_m[rotor];
  }
};
MixerDerivative DifferentiateMix(const VehicleParams& nominal, const ThrustMoment& command);

}  // namespace perch
