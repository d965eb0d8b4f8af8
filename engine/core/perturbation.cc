#include "engine/core/perturbation.h"

namespace perch {
namespace {

double At(const Perturbation& p, PerturbationTarget t) { return p[static_cast<std::size_t>(t)]; }

}  // namespace

bool IsVehicleParameter(PerturbationTarget target) {
  const auto i = static_cast<std::size_t>(target);
  return i >= static_cast<std::size_t>(PerturbationTarget::kMass) && i <= static_cast<std::size_t>(PerturbationTarget::kDrag);
}

bool IsWindParameter(PerturbationTarget target) {
  const auto i = static_cast<std::size_t>(target);
  return i >= static_cast<std::size_t>(PerturbationTarget::kWindU) && i < kPerturbationCount;
}

std::optional<double> NominalValue(const VehicleParams& nominal, PerturbationTarget target) {
  switch (target) {
    case PerturbationTarget::kMass: return nominal.mass_kg;
    case PerturbationTarget::kInertia: return nominal.inertia_kgm2;
    case PerturbationTarget::kMotorGain: return nominal.motor_gain_per_s;
    case PerturbationTarget::kThrustCoefficient: return nominal.thrust_coefficient_Ns2;
    case PerturbationTarget::kMaxThrustRatio: return nominal.max_thrust_ratio;
    case PerturbationTarget::kMinThrustRatio: return nominal.min_thrust_ratio;
    case PerturbationTarget::kDrag: return nominal.drag_coefficient_Nspm;
    default: return std::nullopt;
  }
}

State PerturbedInitialState(const Plan& plan, const RotorSpeeds& initial_rotors_radps, const Perturbation& p) {
  const ReferencePoint& start = plan.start();
  State s{};
  s[kX] = start.x_m + At(p, PerturbationTarget::kX0);
  s[kZ] = start.z_m + At(p, PerturbationTarget::kZ0);
  s[kPitch] = start.pitch_rad + At(p, PerturbationTarget::kPitch0);
  s[kU] = start.u_mps + At(p, PerturbationTarget::kU0);
  s[kW] = start.w_mps + At(p, PerturbationTarget::kW0);
  s[kQ] = start.pitch_rate_radps + At(p, PerturbationTarget::kQ0);
  for (std::size_t i = 0; i < 4; ++i) {
    s[kRotor1 + i] = initial_rotors_radps[i] + At(p, PerturbationTarget::kRotorSpeed0);
  }
  return s;
}

VehicleParams PerturbedPlant(const VehicleParams& nominal, const Perturbation& p) {
  VehicleParams plant = nominal;
  plant.mass_kg += At(p, PerturbationTarget::kMass);
  plant.inertia_kgm2 += At(p, PerturbationTarget::kInertia);
  plant.motor_gain_per_s += At(p, PerturbationTarget::kMotorGain);
  plant.thrust_coefficient_Ns2 += At(p, PerturbationTarget::kThrustCoefficient);
  plant.drag_coefficient_Nspm += At(p, PerturbationTarget::kDrag);
  // Motor limits are rotor-speed limits of the motors themselves: a heavier frame or a different
  // propeller (C_F) does not change how fast the motor can spin. The ratio dispersions are given
  // relative to the nominal hover thrust; the plant's ratios are then re-expressed so that its
  // rotor-speed limits are the dispersed nominal ones.
  if (At(p, PerturbationTarget::kMass) == 0.0 && At(p, PerturbationTarget::kThrustCoefficient) == 0.0 &&
      At(p, PerturbationTarget::kMaxThrustRatio) == 0.0 && At(p, PerturbationTarget::kMinThrustRatio) == 0.0) {
    return plant;  // keep the nominal ratios bit for bit
  }
  const double nominal_hover_N = nominal.HoverThrustPerRotorN();
  const double omega_max_sq =
      (nominal.max_thrust_ratio + At(p, PerturbationTarget::kMaxThrustRatio)) * nominal_hover_N /
      nominal.thrust_coefficient_Ns2;
  const double omega_min_sq =
      (nominal.min_thrust_ratio + At(p, PerturbationTarget::kMinThrustRatio)) * nominal_hover_N /
      nominal.thrust_coefficient_Ns2;
  const double plant_hover_N = plant.HoverThrustPerRotorN();
  plant.max_thrust_ratio = plant.thrust_coefficient_Ns2 * omega_max_sq / plant_hover_N;
  plant.min_thrust_ratio = plant.thrust_coefficient_Ns2 * omega_min_sq / plant_hover_N;
  return plant;
}

Wind PerturbedWind(const Perturbation& p) {
  Wind wind;
  wind.steady = {At(p, PerturbationTarget::kWindU), At(p, PerturbationTarget::kWindW)};
  wind.gust_peak = {At(p, PerturbationTarget::kGustU), At(p, PerturbationTarget::kGustW)};
  wind.gust_start_s = At(p, PerturbationTarget::kGustStart);
  wind.gust_duration_s = At(p, PerturbationTarget::kGustDuration);
  return wind;
}

}  // namespace perch
