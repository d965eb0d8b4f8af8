#include "engine/core/vehicle.h"

#include <cmath>

#include "engine/core/format.h"

namespace perch {

double VehicleParams::HoverRotorSpeed() const {
  return std::sqrt(HoverThrustPerRotorN() / thrust_coefficient_Ns2);
}
double VehicleParams::MaxRotorSpeed() const {
  return std::sqrt(MaxThrustPerRotorN() / thrust_coefficient_Ns2);
}
double VehicleParams::MinRotorSpeed() const {
  return std::sqrt(MinThrustPerRotorN() / thrust_coefficient_Ns2);
}

bool VehicleParams::IsValid(std::string* error) const {
  struct Positive { const char* name; double value; };
  const Positive positives[] = {
      {"mass_kg", mass_kg},
      {"inertia_kgm2", inertia_kgm2},
      {"arm_length_m", arm_length_m},
      {"gravity_mps2", gravity_mps2},
      {"thrust_coefficient_Ns2", thrust_coefficient_Ns2},
      {"motor_gain_per_s", motor_gain_per_s},
      {"max_thrust_ratio", max_thrust_ratio},
  };
  for (const Positive& p : positives) {
    if (!std::isfinite(p.value) || p.value <= 0.0) {
      *error = ViolatedConstraint("vehicle." + std::string(p.name), p.value, std::string(p.name) + " > 0");
      return false;
    }
  }
  if (!std::isfinite(moment_coefficient_Nms2) || moment_coefficient_Nms2 < 0.0) {
    *error = ViolatedConstraint("vehicle.moment_coefficient_Nms2", moment_coefficient_Nms2,
                                "moment_coefficient_Nms2 >= 0");
    return false;
  }
  if (!std::isfinite(drag_coefficient_Nspm) || drag_coefficient_Nspm < 0.0) {
    *error = ViolatedConstraint("vehicle.drag_coefficient_Nspm", drag_coefficient_Nspm, "drag_coefficient_Nspm >= 0");
    return false;
  }
  if (!std::isfinite(min_thrust_ratio) || min_thrust_ratio < 0.0 || min_thrust_ratio >= 1.0) {
    *error = ViolatedConstraint("vehicle.min_thrust_ratio", min_thrust_ratio, "0 <= min_thrust_ratio < 1");
    return false;
  }
  if (max_thrust_ratio <= 1.0) {
    *error = ViolatedConstraint("vehicle.max_thrust_ratio", max_thrust_ratio,
                                "max_thrust_ratio > 1 (the rotors must be able to hover)");
    return false;
  }
  return true;
}

}  // namespace perch
