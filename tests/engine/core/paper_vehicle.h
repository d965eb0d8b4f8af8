// The paper's Table 1 vehicle written out for tests, rather than taken from the defaults, so that a
// changed default does not silently change what closed forms are checked against.
#pragma once

#include "engine/core/vehicle.h"

namespace perch {

inline VehicleParams PaperVehicle() {
  VehicleParams v;
  v.mass_kg = 0.235;
  v.inertia_kgm2 = 0.002;
  v.arm_length_m = 0.075;
  v.gravity_mps2 = 9.82;
  v.thrust_coefficient_Ns2 = 0.0015;
  v.motor_gain_per_s = 20.0;
  v.max_thrust_ratio = 1.8;
  v.min_thrust_ratio = 0.0;
  return v;
}

}  // namespace perch
