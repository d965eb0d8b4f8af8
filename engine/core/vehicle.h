// Vehicle parameters of the longitudinal quadrotor model (the paper's Table 1 plus the motor
// limits of its section 3.3), with the derived hover and limit quantities and a validity check.
#pragma once

#include <string>

#include "engine/core/status.h"

namespace perch {

struct VehicleParams {
  double mass_kg = 0.235;
  double inertia_kgm2 = 0.002;       // about the body y axis (pitch)
  double arm_length_m = 0.075;       // centre of mass to rotor, the pitch moment arm
  double gravity_mps2 = 9.82;
  double thrust_coefficient_Ns2 = 0.0015;  // F_i = C_F * omega_i^2
  double moment_coefficient_Nms2 = 0.0002;  // yaw drag; cancels in the planar model, kept for reports
  double motor_gain_per_s = 20.0;    // k_m in d(omega)/dt = k_m (omega_cmd - omega)
  double max_thrust_ratio = 1.8;     // per-rotor maximum thrust / per-rotor hover thrust
  double min_thrust_ratio = 0.0;     // per-rotor minimum thrust / per-rotor hover thrust
  // Linear aerodynamic drag F = -D (v - v_wind), isotropic in the plane (N s/m). The paper's model
  // has none, and neither do the plan and the controllers: it is never a vehicle key, only the
  // plant dispersion drag_coefficient_Nspm (engine/core/perturbation.h), which is how wind reaches the
  // plant. docs/model.md gives the choice of a linear law.
  double drag_coefficient_Nspm = 0.0;

  double HoverThrustPerRotorN() const { return mass_kg * gravity_mps2 / 4.0; }
  double MaxThrustPerRotorN() const { return max_thrust_ratio * HoverThrustPerRotorN(); }
  double MinThrustPerRotorN() const { return min_thrust_ratio * HoverThrustPerRotorN(); }
  double HoverRotorSpeed() const;  // rad/s
  double MaxRotorSpeed() const;    // rad/s
  double MinRotorSpeed() const;    // rad/s

  // Ceres-style checks (kBadInput), each naming `path`.key ("vehicle.mass_kg = -1. Violated constraint:
  // mass_kg > 0"). A Monte Carlo sample's dispersed plant that is not physical is not simulated
  // (outcome invalid_sample); one that is physical but cannot hover is flown and fails
  // (cannot_hover). The nominal vehicle must be both (IsValid).
  // Physical: mass, inertia, arm, gravity, C_F, k_m and the maximum thrust positive, the yaw and
  // drag coefficients non-negative, 0 <= min_thrust_ratio < max_thrust_ratio (the motors' speed
  // limits exist and are ordered), every value finite.
  Status IsPhysical(const std::string& path = "vehicle") const;
  // Can hover: min_thrust_ratio < 1 < max_thrust_ratio (assumes IsPhysical).
  Status CanHover(const std::string& path = "vehicle") const;
  // IsPhysical and CanHover, with min_thrust_ratio checked as the vehicle section's one range
  // "0 <= min_thrust_ratio < 1" (engine/study/section_tables.cc).
  Status IsValid() const;
};

}  // namespace perch
