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

bool VehicleParams::IsPhysical(std::string* error, const std::string& path) const {
  const std::string prefix = path + ".";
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
      *error = ViolatedConstraint(prefix + p.name, p.value, std::string(p.name) + " > 0");
      return false;
    }
  }
  if (!std::isfinite(moment_coefficient_Nms2) || moment_coefficient_Nms2 < 0.0) {
    *error = ViolatedConstraint(prefix + "moment_coefficient_Nms2", moment_coefficient_Nms2,
                                "moment_coefficient_Nms2 >= 0");
    return false;
  }
  if (!std::isfinite(drag_coefficient_Nspm) || drag_coefficient_Nspm < 0.0) {
    *error = ViolatedConstraint(prefix + "drag_coefficient_Nspm", drag_coefficient_Nspm, "drag_coefficient_Nspm >= 0");
    return false;
  }
  // The constraints carry no values of their own, so that samples breaking one group together
  // (summary.json's invalid.by_constraint).
  if (!std::isfinite(min_thrust_ratio) || min_thrust_ratio < 0.0) {
    *error = ViolatedConstraint(prefix + "min_thrust_ratio", min_thrust_ratio, "min_thrust_ratio >= 0");
    return false;
  }
  if (min_thrust_ratio >= max_thrust_ratio) {
    *error = ViolatedConstraint(prefix + "min_thrust_ratio", min_thrust_ratio, "min_thrust_ratio < max_thrust_ratio");
    return false;
  }
  return true;
}

bool VehicleParams::CanHover(std::string* error, const std::string& path) const {
  if (max_thrust_ratio <= 1.0) {
    *error = ViolatedConstraint(path + ".max_thrust_ratio", max_thrust_ratio,
                                "max_thrust_ratio > 1 (the rotors must be able to hover)");
    return false;
  }
  if (min_thrust_ratio >= 1.0) {
    *error = ViolatedConstraint(path + ".min_thrust_ratio", min_thrust_ratio,
                                "min_thrust_ratio < 1 (the rotors must be able to hover)");
    return false;
  }
  return true;
}

bool VehicleParams::IsValid(std::string* error) const {
  if (!(min_thrust_ratio >= 0.0 && min_thrust_ratio < 1.0)) {
    *error = ViolatedConstraint("vehicle.min_thrust_ratio", min_thrust_ratio, "0 <= min_thrust_ratio < 1");
    return false;
  }
  return IsPhysical(error) && CanHover(error);
}

}  // namespace perch
