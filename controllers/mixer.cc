#include "controllers/mixer.h"

#include <algorithm>
#include <cmath>

namespace perch {
namespace {

// The force of each rotor pair (tail, nose) and its derivative on the branch the mixing took: the
// one computation that MixToRotorSpeeds and DifferentiateMix share, so the derivative belongs to
// the forces commanded.
struct PairForces {
  double force_N[2] = {0.0, 0.0};          // tail, nose
  double dforce_dthrust[2] = {0.0, 0.0};   // 1/4 where the force moves with the collective
  double dforce_dmoment[2] = {0.0, 0.0};   // 1/m
};
constexpr int kTail = 0, kNose = 1;

PairForces PerRotorClipForces(const VehicleParams& nominal, const ThrustMoment& command) {
  const double f_min = nominal.MinThrustPerRotorN();
  const double f_max = nominal.MaxThrustPerRotorN();
  const double collective = command.thrust_N / 4.0;
  const double differential = command.moment_Nm / (4.0 * nominal.arm_length_m);
  const double raw[2] = {collective - differential, collective + differential};
  const double dmoment[2] = {-1.0 / (4.0 * nominal.arm_length_m), 1.0 / (4.0 * nominal.arm_length_m)};
  PairForces out;
  for (int side = kTail; side <= kNose; ++side) {
    out.force_N[side] = std::clamp(raw[side], f_min, f_max);
    const bool free = raw[side] >= f_min && raw[side] <= f_max;
    out.dforce_dthrust[side] = free ? 0.25 : 0.0;
    out.dforce_dmoment[side] = free ? dmoment[side] : 0.0;
  }
  return out;
}

PairForces MomentFirstForces(const VehicleParams& nominal, const ThrustMoment& command) {
  const double f_min = nominal.MinThrustPerRotorN();
  const double f_max = nominal.MaxThrustPerRotorN();
  // Half the nose-tail difference per rotor, limited to what the rotor range can give.
  const double half_span = 0.5 * (f_max - f_min);
  const double raw_differential = command.moment_Nm / (4.0 * nominal.arm_length_m);
  const double differential = std::clamp(raw_differential, -half_span, half_span);
  const bool differential_free = raw_differential >= -half_span && raw_differential <= half_span;
  // Collective per rotor, shifted so both rotor pairs stay within [f_min, f_max].
  const double raw_collective = command.thrust_N / 4.0;
  const double lo = f_min + std::abs(differential);
  const double hi = f_max - std::abs(differential);
  const double collective = std::clamp(raw_collective, lo, hi);
  // std::clamp is min(max(v, lo), hi): the upper bound wins when rounding puts lo an ulp above hi.
  const bool collective_high = hi < std::max(raw_collective, lo);
  const bool collective_low = !collective_high && raw_collective < lo;

  PairForces out;
  out.force_N[kTail] = collective - differential;
  out.force_N[kNose] = collective + differential;
  const double ddiff_dM = differential_free ? 1.0 / (4.0 * nominal.arm_length_m) : 0.0;
  // A shifted collective sits at f_min + |differential| or f_max - |differential|: it follows the
  // differential (with its sign) instead of the thrust.
  const double sign = static_cast<double>((differential > 0.0) - (differential < 0.0));
  double dcoll_dM = 0.0;
  double dcoll_dT = 0.0;
  if (collective_low) {
    dcoll_dM = sign * ddiff_dM;
  } else if (collective_high) {
    dcoll_dM = -sign * ddiff_dM;
  } else {
    dcoll_dT = 0.25;
  }
  out.dforce_dthrust[kTail] = out.dforce_dthrust[kNose] = dcoll_dT;
  out.dforce_dmoment[kTail] = dcoll_dM - ddiff_dM;
  out.dforce_dmoment[kNose] = dcoll_dM + ddiff_dM;
  return out;
}

PairForces MixForces(MixerKind mixer, const VehicleParams& nominal, const ThrustMoment& command) {
  return mixer == MixerKind::kPerRotorClip ? PerRotorClipForces(nominal, command)
                                           : MomentFirstForces(nominal, command);
}

double SpeedFor(double force_N, double thrust_coefficient_Ns2) {
  return std::sqrt(std::max(force_N, 0.0) / thrust_coefficient_Ns2);
}

}  // namespace

RotorSpeeds MixToRotorSpeeds(MixerKind mixer, const VehicleParams& nominal, const ThrustMoment& command) {
  const PairForces forces = MixForces(mixer, nominal, command);
  const double omega_tail = SpeedFor(forces.force_N[kTail], nominal.thrust_coefficient_Ns2);
  const double omega_nose = SpeedFor(forces.force_N[kNose], nominal.thrust_coefficient_Ns2);
  return {omega_tail, omega_tail, omega_nose, omega_nose};
}

MixerDerivative DifferentiateMix(MixerKind mixer, const VehicleParams& nominal, const ThrustMoment& command) {
  const PairForces forces = MixForces(mixer, nominal, command);
  const double c = nominal.thrust_coefficient_Ns2;
  MixerDerivative d;
  for (int side = kTail; side <= kNose; ++side) {
    const double force = forces.force_N[side];
    const double omega = SpeedFor(force, c);
    const double domega_dF = force > 0.0 ? 0.5 / (c * omega) : 0.0;
    for (std::size_t rotor = 2 * side; rotor < 2 * static_cast<std::size_t>(side) + 2; ++rotor) {
      d.speeds[rotor] = omega;
      d.dforce_dthrust_per_N[rotor] = forces.dforce_dthrust[side];
      d.dforce_dmoment_per_m[rotor] = forces.dforce_dmoment[side];
      d.dspeed_dforce_radps_per_N[rotor] = domega_dF;
    }
  }
  return d;
}

}  // namespace perch
