#include "controllers/mixer.h"

#include <algorithm>
#include <cmath>

namespace perch {
namespace {

// The per-rotor forces of both pairs and the branch each clamp took: the one computation that
// MixToRotorSpeeds and DifferentiateMix share, so the derivative belongs to the forces commanded.
struct PairForces {
  double tail_N = 0.0;
  double nose_N = 0.0;
  double differential_N = 0.0;  // half the nose-tail difference, after its clamp
  bool differential_free = false;  // the moment fits: the differential moves with M
  bool collective_low = false;     // shifted up to f_min + |differential|
  bool collective_high = false;    // shifted down to f_max - |differential|
};

PairForces MixForces(const VehicleParams& nominal, const ThrustMoment& command) {
  const double f_min = nominal.MinThrustPerRotorN();
  const double f_max = nominal.MaxThrustPerRotorN();
  PairForces out;
  // Half the nose-tail difference per rotor, limited to what the rotor range can give.
  const double half_span = 0.5 * (f_max - f_min);
  const double raw_differential = command.moment_Nm / (4.0 * nominal.arm_length_m);
  out.differential_N = std::clamp(raw_differential, -half_span, half_span);
  out.differential_free = raw_differential >= -half_span && raw_differential <= half_span;
  // Collective per rotor, shifted so both rotor pairs stay within [f_min, f_max].
  const double raw_collective = command.thrust_N / 4.0;
  const double lo = f_min + std::abs(out.differential_N);
  const double hi = f_max - std::abs(out.differential_N);
  const double collective = std::clamp(raw_collective, lo, hi);
  // std::clamp is min(max(v, lo), hi): the upper bound wins when rounding puts lo an ulp above hi.
  out.collective_high = hi < std::max(raw_collective, lo);
  out.collective_low = !out.collective_high && raw_collective < lo;
  out.nose_N = collective + out.differential_N;
  out.tail_N = collective - out.differential_N;
  return out;
}

double SpeedFor(double force_N, double thrust_coefficient_Ns2) {
  return std::sqrt(std::max(force_N, 0.0) / thrust_coefficient_Ns2);
}

}  // namespace

RotorSpeeds MixToRotorSpeeds(const VehicleParams& nominal, const ThrustMoment& command) {
  const PairForces forces = MixForces(nominal, command);
  const double omega_nose = SpeedFor(forces.nose_N, nominal.thrust_coefficient_Ns2);
  const double omega_tail = SpeedFor(forces.tail_N, nominal.thrust_coefficient_Ns2);
  return {omega_tail, omega_tail, omega_nose, omega_nose};
}

MixerDerivative DifferentiateMix(const VehicleParams& nominal, const ThrustMoment& command) {
  const PairForces forces = MixForces(nominal, command);
  const double c = nominal.thrust_coefficient_Ns2;
  MixerDerivative d;
  const double ddiff_dM = forces.differential_free ? 1.0 / (4.0 * nominal.arm_length_m) : 0.0;
  // A shifted collective sits at f_min + |differential| or f_max - |differential|: it follows the
  // differential (with its sign) instead of the thrust.
  const double sign = static_cast<double>((forces.differential_N > 0.0) - (forces.differential_N < 0.0));
  double dcoll_dM = 0.0;
  if (forces.collective_low) {
    dcoll_dM = sign * ddiff_dM;
  } else if (forces.collective_high) {
    dcoll_dM = -sign * ddiff_dM;
  } else {
    d.dforce_dthrust_per_N = 0.25;
  }
  const double force[2] = {forces.tail_N, forces.nose_N};
  const double dforce_dM[2] = {dcoll_dM - ddiff_dM, dcoll_dM + ddiff_dM};
  for (std::size_t side = 0; side < 2; ++side) {
    const double omega = SpeedFor(force[side], c);
    const double domega_dF = force[side] > 0.0 ? 0.5 / (c * omega) : 0.0;
    for (std::size_t rotor = 2 * side; rotor < 2 * side + 2; ++rotor) {
      d.speeds[rotor] = omega;
      d.dforce_dmoment_per_m[rotor] = dforce_dM[side];
      d.dspeed_dforce_radps_per_N[rotor] = domega_dF;
    }
  }
  return d;
}

}  // namespace perch
