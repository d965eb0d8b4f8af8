#include "controllers/tracking.h"

#include <cmath>
#include <string>

#include "controllers/registry.h"
#include "engine/core/config_reader.h"

namespace perch {
namespace {

// The law's keys of a controller entry (gains and switches), shared by both types; the registry
// rejects unknown keys after the factory returns.
TrackingOptions ReadTrackingOptions(ConfigMap& options) {
  TrackingOptions o;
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

}  // namespace

ControlOutput TrackingController::Compute(double t_s, const State& state, const Plan& plan) const {
  return Law(state, plan.AtTime(ReferenceTime(indexing_, t_s, state, plan)));
}

ControlOutput TrackingController::Law(const State& state, const ReferencePoint& reference) const {
  const double m = nominal_.mass_kg;
  const double ex = state[kX] - reference.x_m;
  const double ez = state[kZ] - reference.z_m;
  const double evx = state[kU] - reference.u_mps;
  const double evz = state[kW] - reference.w_mps;
  double fx = -options_.position_gain_Npm * ex - options_.velocity_gain_Nspm * evx;
  double fz = -options_.position_gain_Npm * ez - options_.velocity_gain_Nspm * evz + m * nominal_.gravity_mps2;
  if (options_.acceleration_feedforward) {
    fx += m * reference.ax_mps2;
    fz += m * reference.az_mps2;
  }
  const double pitch = state[kPitch];
  ControlOutput out;
  out.reference = reference;
  out.command.thrust_N = -fx * std::sin(pitch) + fz * std::cos(pitch);
  out.pitch_command_rad = options_.pitch_command == PitchCommandSource::kThrustDirection ? std::atan2(-fx, fz)
                                                                                          : reference.pitch_rad;
  double moment = -options_.pitch_gain_Nmprad * (pitch - out.pitch_command_rad) -
                  options_.pitch_rate_gain_Nmsprad * (state[kQ] - reference.pitch_rate_radps);
  if (options_.pitch_accel_feedforward) moment += nominal_.inertia_kgm2 * reference.pitch_accel_radps2;
  if (options_.lag_compensation) {
    moment += nominal_.inertia_kgm2 * reference.pitch_jerk_radps3 / nominal_.motor_gain_per_s;
  }
  out.command.moment_Nm = moment;
  return out;
}

namespace {

// The two registry types: the same options, the indexing fixed by the type.
std::unique_ptr<Controller> MakeGtc(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<TrackingController>(ReadTrackingOptions(options), ReferenceIndexing::kTime, context.nominal);
}

std::unique_ptr<Controller> MakeMod(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<TrackingController>(ReadTrackingOptions(options), ReferenceIndexing::kPosition,
                                              context.nominal);
}

}  // namespace

PERCH_REGISTER_CONTROLLER("gtc", MakeGtc);
PERCH_REGISTER_CONTROLLER("mod", MakeMod);

}  // namespace perch
