#include "controllers/gtc.h"

#include <cmath>

#include "controllers/registry.h"

namespace perch {

GtcOptions ReadGtcOptions(ConfigMap& options) {
  GtcOptions o;
  const struct { const char* key; double* value; } gains[] = {
      {"position_gain_Npm", &o.position_gain_Npm},
      {"velocity_gain_Nspm", &o.velocity_gain_Nspm},
      {"pitch_gain_Nmprad", &o.pitch_gain_Nmprad},
      {"pitch_rate_gain_Nmsprad", &o.pitch_rate_gain_Nmsprad},
  };
  for (const auto& gain : gains) {
    options.Read(gain.key, gain.value);
    options.Require(gain.key, *gain.value >= 0.0, *gain.value, std::string(gain.key) + " >= 0");
  }
  options.ReadEnum("pitch_command", &o.pitch_command);
  options.Read("acceleration_feedforward", &o.acceleration_feedforward);
  options.Read("pitch_accel_feedforward", &o.pitch_accel_feedforward);
  options.Read("lag_compensation", &o.lag_compensation);
  return o;
}

ControlOutput GtcLaw(const GtcOptions& options, const VehicleParams& nominal, const State& state,
                     const ReferencePoint& reference) {
  const double m = nominal.mass_kg;
  const double ex = state[kX] - reference.x_m;
  const double ez = state[kZ] - reference.z_m;
  const double evx = state[kU] - reference.u_mps;
  const double evz = state[kW] - reference.w_mps;
  double fx = -options.position_gain_Npm * ex - options.velocity_gain_Nspm * evx;
  double fz = -options.position_gain_Npm * ez - options.velocity_gain_Nspm * evz + m * nominal.gravity_mps2;
  if (options.acceleration_feedforward) {
    fx += m * reference.ax_mps2;
    fz += m * reference.az_mps2;
  }
  const double pitch = state[kPitch];
  ControlOutput out;
  out.reference = reference;
  out.command.thrust_N = -fx * std::sin(pitch) + fz * std::cos(pitch);
  out.pitch_command_rad = options.pitch_command == PitchCommandSource::kThrustDirection ? std::atan2(-fx, fz)
                                                                                         : reference.pitch_rad;
  double moment = -options.pitch_gain_Nmprad * (pitch - out.pitch_command_rad) -
                  options.pitch_rate_gain_Nmsprad * (state[kQ] - reference.pitch_rate_radps);
  if (options.pitch_accel_feedforward) moment += nominal.inertia_kgm2 * reference.pitch_accel_radps2;
  if (options.lag_compensation) {
    moment += nominal.inertia_kgm2 * reference.pitch_jerk_radps3 / nominal.motor_gain_per_s;
  }
  out.command.moment_Nm = moment;
  return out;
}

ControlOutput GtcController::Compute(double t_s, const State& state, const Plan& plan) const {
  return GtcLaw(options_, nominal_, state, plan.AtTime(t_s));
}

namespace {

std::unique_ptr<Controller> MakeGtc(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<GtcController>(ReadGtcOptions(options), context.nominal);
}

}  // namespace

PERCH_REGISTER_CONTROLLER("gtc", MakeGtc);

}  // namespace perch
