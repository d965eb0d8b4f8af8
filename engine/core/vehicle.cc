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

Status VehicleParams::IsPhysical(const std::string& path) const {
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
      return Status::BadInput(ViolatedConstraint(prefix + p.name, p.value, std::string(p.name) + " > 0"));
    }
  }
  if (!std::isfinite(moment_coefficient_Nms2) || moment_coefficient_Nms2 < 0.0) {
    return Status::BadInput(ViolatedConstraint(prefix + "moment_coefficient_Nms2", moment_coefficient_Nms2,
                                               "moment_coefficient_Nms2 >= 0"));
  }
  if (!std::isfinite(drag_coefficient_Nspm) || drag_coefficient_Nspm < 0.0) {
    return Status::BadInput(
        ViolatedConstraint(prefix + "drag_coefficient_Nspm", drag_coefficient_Nspm, "drag_coefficient_Nspm >= 0"));
  }
  // The constraints carry no values of their own, so that samples breaking one group together
  // (summary.json's invalid.by_constraint).
  if (!std::isfinite(min_thrust_ratio) || min_thrust_ratio < 0.0) {
    return Status::BadInput(ViolatedConstraint(prefix + "min_thrust_ratio", min_thrust_ratio, "min_thrust_ratio >= 0"));
  }
  if (min_thrust_ratio >= max_thrust_ratio) {
    return Status::BadInput(
        ViolatedConstraint(prefix + "min_thrust_ratio", min_thrust_ratio, "min_thrust_ratio < max_thrust_ratio"));
  }
  return Status::Ok();
}

Status VehicleParams::CanHover(const std::string& path) const {
  if (max_thrust_ratio <= 1.0) {
    return Status::BadInput(ViolatedConstraint(path + ".max_thrust_ratio", max_thrust_ratio,
                                               "max_thrust_ratio > 1 (the rotors must be able to hover)"));
  }
  if (min_thrust_ratio >= 1.0) {
    return Status::BadInput(ViolatedConstraint(path + ".min_thrust_ratio", min_thrust_ratio,
                                               "min_thrust_ratio < 1 (the rotors must be able to hover)"));
  }
  return Status::Ok();
}

Status VehicleParams::IsValid() const {
  if (!(min_thrust_ratio >= 0.0 && min_thrust_ratio < 1.0)) {
    return Status::BadInput(
        ViolatedConstraint("vehicle.min_thrust_ratio", min_thrust_ratio, "0 <= min_thrust_ratio < 1"));
  }
  if (Status physical = IsPhysical(); !physical.ok()) return physical;
  return CanHover();
}

}  // namespace perch
