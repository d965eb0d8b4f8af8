// What a sample or a case may change: additive errors on the planned initial state and additive
// dispersions of the simulated plant's parameters. A dispersed parameter changes the plant only;
// the plan, the mixer and the controllers keep the nominal vehicle.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "engine/core/enum_names.h"
#include "engine/core/model.h"
#include "engine/core/plan.h"
#include "engine/core/vehicle.h"
#include "engine/core/wind.h"

namespace perch {

enum class PerturbationTarget : std::size_t {
  kX0 = 0,             // x0_m: initial horizontal position error (m)
  kZ0,                 // z0_m: initial height error (m)
  kPitch0,             // pitch0_rad: initial pitch error (rad)
  kU0,                 // u0_mps: initial horizontal speed error (m/s)
  kW0,                 // w0_mps: initial vertical speed error (m/s)
  kQ0,                 // q0_radps: initial pitch-rate error (rad/s)
  kRotorSpeed0,        // rotor_speed0_radps: error on all four initial rotor speeds (rad/s)
  kMass,               // mass_kg: plant mass dispersion (kg)
  kInertia,            // inertia_kgm2: plant inertia dispersion (kg m^2)
  kMotorGain,          // motor_gain_per_s: plant motor-lag gain dispersion (1/s)
  kThrustCoefficient,  // thrust_coefficient_Ns2: plant C_F dispersion (N s^2)
  kMaxThrustRatio,     // max_thrust_ratio: plant motor upper limit dispersion (-)
  kMinThrustRatio,     // min_thrust_ratio: plant motor lower limit dispersion (-)
  kDrag,               // drag_coefficient_Nspm: plant linear drag D, nominal 0 (N s/m)
  // The air (engine/core/wind.h); it acts through the drag, so it needs drag_coefficient_Nspm > 0.
  kWindU,              // wind_u_mps: steady wind along x, towards the wall (m/s)
  kWindW,              // wind_w_mps: steady wind along z, up (m/s)
  kGustU,              // gust_u_mps: peak of the 1-cosine gust along x (m/s)
  kGustW,              // gust_w_mps: peak of the 1-cosine gust along z (m/s)
  kGustStart,          // gust_start_s: time the gust begins (s)
  kGustDuration,       // gust_duration_s: its length; 0: no gust (s)
  kCount
};
constexpr std::size_t kPerturbationCount = static_cast<std::size_t>(PerturbationTarget::kCount);

// The YAML / CSV name of each target, which carries its unit ("u0_mps"), in enum order: the order
// in which the loader lists them and reads `monte_carlo.perturbations`.
inline constexpr EnumName<PerturbationTarget> kPerturbationTargetNames[] = {
    {PerturbationTarget::kX0, "x0_m"},
    {PerturbationTarget::kZ0, "z0_m"},
    {PerturbationTarget::kPitch0, "pitch0_rad"},
    {PerturbationTarget::kU0, "u0_mps"},
    {PerturbationTarget::kW0, "w0_mps"},
    {PerturbationTarget::kQ0, "q0_radps"},
    {PerturbationTarget::kRotorSpeed0, "rotor_speed0_radps"},
    {PerturbationTarget::kMass, "mass_kg"},
    {PerturbationTarget::kInertia, "inertia_kgm2"},
    {PerturbationTarget::kMotorGain, "motor_gain_per_s"},
    {PerturbationTarget::kThrustCoefficient, "thrust_coefficient_Ns2"},
    {PerturbationTarget::kMaxThrustRatio, "max_thrust_ratio"},
    {PerturbationTarget::kMinThrustRatio, "min_thrust_ratio"},
    {PerturbationTarget::kDrag, "drag_coefficient_Nspm"},
    {PerturbationTarget::kWindU, "wind_u_mps"},
    {PerturbationTarget::kWindW, "wind_w_mps"},
    {PerturbationTarget::kGustU, "gust_u_mps"},
    {PerturbationTarget::kGustW, "gust_w_mps"},
    {PerturbationTarget::kGustStart, "gust_start_s"},
    {PerturbationTarget::kGustDuration, "gust_duration_s"}};
static_assert(std::size(kPerturbationTargetNames) == kPerturbationCount, "one name per target");
constexpr std::span<const EnumName<PerturbationTarget>> NamesOf(PerturbationTarget) { return kPerturbationTargetNames; }
// Mass through drag: the plant's parameters (not the initial state, not the air).
bool IsVehicleParameter(PerturbationTarget target);
bool IsWindParameter(PerturbationTarget target);
// The nominal value a plant target's dispersion is added to, which a relative dispersion is a
// fraction of; none for the initial-state errors and the air, whose nominal is "as planned" / calm.
std::optional<double> NominalValue(const VehicleParams& nominal, PerturbationTarget target);

// One value per target; zero means "as planned".
using Perturbation = std::array<double, kPerturbationCount>;

// The planned initial state (rotors as chosen by `initial_rotors_radps`) plus the state errors.
State PerturbedInitialState(const Plan& plan, const RotorSpeeds& initial_rotors_radps, const Perturbation& p);
// The nominal vehicle plus the parameter dispersions (the plant of one run).
VehicleParams PerturbedPlant(const VehicleParams& nominal, const Perturbation& p);
// The air of one run (calm when every wind target is zero).
Wind PerturbedWind(const Perturbation& p);

}  // namespace perch
