#include "controllers/tracking.h"

#include <cmath>
#include <string>
#include <vector>

#include "controllers/option_table.h"
#include "controllers/registry.h"
#include "engine/core/config_reader.h"

namespace perch {
namespace {

// The law's keys of a controller entry (gains and switches), shared by both types, with their units
// and meanings (docs/study-format.md; docs/controllers.md gives the why). The registry rejects
// unknown keys after the factory returns.
const std::vector<OptionRow<TrackingOptions>>& TrackingOptionTable() {
  using O = TrackingOptions;
  static const std::vector<OptionRow<O>> table = {
      {"position_gain_Npm", "N/m", "k_p: force per metre of position error", AtLeastZero(&O::position_gain_Npm)},
      {"velocity_gain_Nspm", "N s/m", "k_v: force per m/s of velocity error", AtLeastZero(&O::velocity_gain_Nspm)},
      {"pitch_gain_Nmprad", "N m/rad", "k_theta: moment per radian of pitch error", AtLeastZero(&O::pitch_gain_Nmprad)},
      {"pitch_rate_gain_Nmsprad", "N m s/rad", "k_omega: moment per rad/s of pitch-rate error",
       AtLeastZero(&O::pitch_rate_gain_Nmsprad)},
      {"pitch_command", "",
       "the pitch tracked: thrust_direction points the body axis along f_des (Lee et al.), planned tracks the "
       "plan's pitch whatever the errors",
       AsIs(&O::pitch_command)},
      {"acceleration_feedforward", "", "adds m a_d, the plan's acceleration, to the force",
       AsIs(&O::acceleration_feedforward)},
      {"pitch_accel_feedforward", "", "adds I thetaddot_d, the plan's pitch acceleration, to the moment",
       AsIs(&O::pitch_accel_feedforward)},
      {"lag_compensation", "", "adds I thetadddot_d / k_m to the moment: a lead through the motor lag",
       AsIs(&O::lag_compensation)},
      {"disturbance_observer_radps", "rad/s",
       "L: bandwidth of a disturbance observer whose force estimate the law cancels (0: off, no state)",
       OffAtZero(&O::disturbance_observer_radps)},
  };
  return table;
}

TrackingOptions ReadTrackingOptions(ConfigMap& options) {
  TrackingOptions o;
  ReadOptions(options, TrackingOptionTable(), &o);
  return o;
}

}  // namespace

TrackingController::TrackingController(const TrackingOptions& options, ReferenceIndexing indexing,
                                       const VehicleParams& nominal, double tick_period_s)
    : options_(options), indexing_(indexing), nominal_(nominal), tick_period_s_(tick_period_s) {
  if (options_.disturbance_observer_radps > 0.0) {
    std::vector<std::string> names = {"observer_x_N", "observer_z_N"};
    (tick_period_s_ > 0.0 ? states_.discrete : states_.continuous) = std::move(names);
  }
}

ControlOutput TrackingController::Compute(double t_s, const State& state, const Plan& plan) const {
  return Law(state, plan.AtTime(ReferenceTime(indexing_, t_s, state, plan)), {});
}

ControlOutput TrackingController::ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                                    const ControllerMemory& memory) const {
  const DisturbanceEstimate estimate = states_.empty() ? DisturbanceEstimate{} : Estimate(state, Xi(memory));
  return Law(state, plan.AtTime(ReferenceTime(indexing_, t_s, state, plan)), estimate);
}

std::array<double, 2> TrackingController::ObserverInput(const State& measured) const {
  const double m = nominal_.mass_kg;
  const double L = options_.disturbance_observer_radps;
  double thrust_N = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    thrust_N += nominal_.thrust_coefficient_Ns2 * measured[kRotor1 + i] * measured[kRotor1 + i];
  }
  return {L * m * measured[kU] - thrust_N * std::sin(measured[kPitch]),
          L * m * measured[kW] + thrust_N * std::cos(measured[kPitch]) - m * nominal_.gravity_mps2};
}

DisturbanceEstimate TrackingController::Estimate(const State& measured, std::span<const double> xi) const {
  const double Lm = options_.disturbance_observer_radps * nominal_.mass_kg;
  return {xi[0] + Lm * measured[kU], xi[1] + Lm * measured[kW]};
}

void TrackingController::InitialMemory(const State& measured, const Plan& /*plan*/, std::span<double> continuous,
                                       std::span<double> discrete) const {
  if (states_.empty()) return;
  const double Lm = options_.disturbance_observer_radps * nominal_.mass_kg;
  std::span<double> xi = tick_period_s_ > 0.0 ? discrete : continuous;
  xi[0] = -Lm * measured[kU];  // d_hat(0) = 0
  xi[1] = -Lm * measured[kW];
}

void TrackingController::MemoryDerivative(double /*t_s*/, const State& measured, const Plan& /*plan*/,
                                          const ControllerMemory& memory, std::span<double> derivative) const {
  const double L = options_.disturbance_observer_radps;
  const std::array<double, 2> input = ObserverInput(measured);
  for (std::size_t i = 0; i < 2; ++i) derivative[i] = -L * memory.continuous[i] - L * input[i];
}

void TrackingController::AdvanceDiscrete(double /*t_s*/, const State& measured, const Plan& /*plan*/,
                                         const ControllerMemory& memory, std::span<double> next) const {
  const double decay = std::exp(-options_.disturbance_observer_radps * tick_period_s_);
  const double gain = -std::expm1(-options_.disturbance_observer_radps * tick_period_s_);  // 1 - e^{-LT}
  const std::array<double, 2> input = ObserverInput(measured);
  for (std::size_t i = 0; i < 2; ++i) next[i] = decay * memory.discrete[i] - gain * input[i];
}

ControlOutput TrackingController::Law(const State& state, const ReferencePoint& reference,
                                      const DisturbanceEstimate& estimate) const {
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
  if (!states_.empty()) {  // bit for bit the law without an observer when it is off
    fx -= estimate.x_N;
    fz -= estimate.z_N;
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

double TickPeriod(const ControllerContext& context) {
  return context.flight_computer.IsDiscrete() ? context.flight_computer.period_s() : 0.0;
}

// The two registry types: the same options, the indexing fixed by the type.
std::unique_ptr<Controller> MakeGtc(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<TrackingController>(ReadTrackingOptions(options), ReferenceIndexing::kTime, context.nominal,
                                              TickPeriod(context));
}

std::unique_ptr<Controller> MakeMod(const ControllerContext& context, ConfigMap& options) {
  return std::make_unique<TrackingController>(ReadTrackingOptions(options), ReferenceIndexing::kPosition,
                                              context.nominal, TickPeriod(context));
}

}  // namespace

PERCH_REGISTER_CONTROLLER("gtc", MakeGtc);
PERCH_REGISTER_CONTROLLER("mod", MakeMod);

}  // namespace perch
