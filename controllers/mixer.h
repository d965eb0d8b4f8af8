// From (total thrust, pitch moment) to the four rotor speed commands, within the rotors' thrust
// limits, using the nominal vehicle (a real mixer does not know a dispersed plant), and the
// derivative of those commands with respect to (thrust, moment) on the branch the mixing takes.
// Two mixers, a `mixer:` key of every controller entry (docs/controllers.md shows their effect):
//   * per_rotor_clip (the default, the paper's section 2: "the desired angular speed is limited to
//     the minimum and maximum value of the electric motor"): the plain split
//     F_nose = T/4 + M/(4L), F_tail = T/4 - M/(4L), each rotor's force clipped on its own to
//     [F_min, F_max]. A saturated rotor loses moment and thrust together, as it happens.
//   * moment_first: when a rotor would leave [F_min, F_max], the moment is kept and the collective
//     thrust shifted (attitude first: at contact the pitch matters more than the height); if even
//     the moment alone does not fit, it is clipped to the largest available.
// Both return omega_cmd = sqrt(F / C_F) per rotor (rotors 1, 2 tail; 3, 4 nose); inside the limits
// they are the same function, bit for bit.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "controllers/controller.h"
#include "engine/core/enum_names.h"
#include "engine/core/model.h"
#include "engine/core/vehicle.h"

namespace perch {

enum class MixerKind { kPerRotorClip, kMomentFirst };
inline constexpr EnumName<MixerKind> kMixerKindNames[] = {
    {MixerKind::kPerRotorClip, "per_rotor_clip"},
    {MixerKind::kMomentFirst, "moment_first"}};
constexpr std::span<const EnumName<MixerKind>> NamesOf(MixerKind) { return kMixerKindNames; }

RotorSpeeds MixToRotorSpeeds(MixerKind mixer, const VehicleParams& nominal, const ThrustMoment& command);

// d omega_cmd_i / d(T, M) of MixToRotorSpeeds at one command, kept as its two chain-rule factors,
// omega_i = omega(F_i) and F_i = F_i(T, M), so that a caller chaining further derivatives
// (the simulator's Jacobian) multiplies in one fixed order. At a kink (a clipped rotor, a clamp of
// the differential or of the collective, a rotor force at zero) the one-sided derivative of the
// branch the mixing takes is given: a clipped quantity does not move with its input.
struct MixerDerivative {
  RotorSpeeds speeds{};  // MixToRotorSpeeds(mixer, nominal, command), bit for bit
  // dF_i / dT: 1/4 for a rotor whose force moves with the collective, 0 when it is clipped
  // (per_rotor_clip) or the collective is shifted (moment_first).
  std::array<double, 4> dforce_dthrust_per_N{};
  // dF_i / dM (1/m): +-1/(4L), 0 for a clipped rotor, plus (moment_first) the collective's shift
  // that keeps a saturated pair at its limit.
  std::array<double, 4> dforce_dmoment_per_m{};
  // d omega_i / dF_i = 1 / (2 C_F omega_i) (rad/s per N); 0 for a rotor commanded to F_i <= 0.
  std::array<double, 4> dspeed_dforce_radps_per_N{};

  double SpeedByThrust(std::size_t rotor) const {
    return dspeed_dforce_radps_per_N[rotor] * dforce_dthrust_per_N[rotor];
  }
  double SpeedByMoment(std::size_t rotor) const {
    return dspeed_dforce_radps_per_N[rotor] * dforce_dmoment_per_m[rotor];
  }
};
MixerDerivative DifferentiateMix(MixerKind mixer, const VehicleParams& nominal, const ThrustMoment& command);

}  // namespace perch
