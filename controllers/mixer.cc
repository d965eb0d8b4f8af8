#include "controllers/mixer.h"

#include <algorithm>
#include <cmath>

namespace perch {

RotorSpeeds MixToRotorSpeeds(const VehicleParams& nominal, const ThrustMoment& command) {
  const double f_min = nominal.MinThrustPerRotorN();
  const double f_max = nominal.MaxThrustPerRotorN();
  // Half the nose-tail difference per rotor, limited to what the rotor range can give.
  const double half_span = 0.5 * (f_max - f_min);
  const double differential = std::clamp(command.moment_Nm / (4.0 * nominal.arm_length_m), -half_span, half_span);
  // Collective per rotor, shifted so both rotor pairs stay within [f_min, f_max].
  const double collective = std::clamp(command.thrust_N / 4.0, f_min + std::abs(differential),
                                       f_max - std::abs(differential));
  const double nose = collective + differential;
  const double tail = collective - differential;
  const double c = nominal.thrust_coefficient_Ns2;
  const double omega_nose = std::sqrt(std::max(nose, 0.0) / c);
  const double omega_tail = std::sqrt(std::max(tail, 0.0) / c);
  return {omega_tail, omega_tail, omega_nose, omega_nose};
}

}  // namespace perch
