// The paper's tracking law, one class for its two variants: geometric tracking control (GTC,
// section 4.1) with the reference indexed by time, and the modified method (Mod, section 4.3) with
// the same law on the reference indexed by the vehicle's position (controllers/reference_indexing.h).
// GTC is after Lee, Leok and McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)"
// (2010), via the paper's reference [29] (Thomas et al., 2015), reduced to the longitudinal plane of
// engine/core/model.h:
//   f_des = -k_p e_p - k_v e_v + m g z_g + m a_d            (section 4.1, first equation)
//   F     = f_des . b3,  b3 = (-sin theta, cos theta)       (F = f_des . R e3)
//   M     = -k_theta (theta - theta_c) - k_omega (q - thetadot_d) + I thetaddot_d
// The paper's "thetadot x I thetadot" term is identically zero in the plane.
// Mod (section 4.3 and its Fig. 5 flow chart) takes every reference quantity (position, velocity,
// acceleration, pitch and its derivatives) at the planned point whose horizontal position equals
// the vehicle's current x, instead of at the current time. Vehicles that start faster or slower then
// cover the same distance with the same pitch schedule over x, which is what the perching geometry
// asks for. The x position error is zero by construction; z, U, W and the attitude are fed back
// against the position-indexed reference.
// Departures and switches (defaults are the paper's intent; docs/controllers.md shows their effect):
//   * pitch_command: thrust_direction (the default) takes theta_c = atan2(-f_x, f_z), the attitude
//     that points b3 along f_des: Lee et al.'s controller, where the errors "form the thrust
//     vector" and the desired attitude follows it; it equals the plan's theta_d at the nominal
//     state. planned takes the plan's theta_d (the paper's e_theta = theta - theta_des read
//     literally): the attitude then never answers a position error, and at pitch pi/2 the thrust
//     has no vertical authority. planned matches the paper's Case1 contact times more closely;
//     docs/reproduction.md gives both against Table 3.
//   * acceleration_feedforward (m a_d) and pitch_accel_feedforward (I thetaddot_d): default on.
//   * lag_compensation: adds I thetadddot_d / k_m to the moment, a first-order lead on the planned
//     moment through the 50 ms motor lag (thrust ~ omega^2 follows its command with about the
//     motor's rate k_m). Default on: without it the nominal Case0 misses the envelope
//     (docs/reproduction.md has the numbers); the paper does not say how it handled the lag.
//   * Mod: the paper does not say whether the pitch-rate reference is rescaled by the actual
//     progress rate (U / U_d); here it is not, as the paper's flow chart looks all quantities up.
//   * disturbance_observer_radps (L > 0; default 0, off): a disturbance observer (Chen et al.,
//     "A nonlinear disturbance observer for robotic manipulators", 2000) estimates the force d the
//     nominal model does not explain (drag, wind, a dispersed mass) and the law cancels it:
//     f_des -= d_hat. With the nominal model m dv/dt = F b3 - m g e_z + d, the rotor speeds the
//     flight computer passes through (F = C_F sum omega_i^2) and an auxiliary state xi (x and z):
//       d_hat = xi + L m v,   dxi/dt = -L xi - L (L m v + F b3 - m g e_z),
//     so that d(d_hat)/dt = L (d - d_hat): d_hat is d through a first-order low-pass of bandwidth L,
//     with no acceleration measured. xi starts at -L m v(0) (d_hat(0) = 0). On a discrete flight
//     computer of period T, xi is a discrete state, the exact zero-order-hold discretisation of the
//     same filter: xi_{k+1} = e^{-LT} xi_k - (1 - e^{-LT}) (L m v_k + F_k b3_k - m g e_z).
//     docs/controllers.md gives the reason for an observer rather than integral action.
// The registry types "gtc" and "mod" are this law with indexing time and position; both read the
// same options (the keys of TrackingOptions), and the indexing is the type's, not a key.
#pragma once

#include <array>
#include <span>

#include "controllers/controller.h"
#include "controllers/reference_indexing.h"
#include "engine/core/enum_names.h"
#include "engine/core/vehicle.h"

namespace perch {

enum class PitchCommandSource { kThrustDirection, kPlanned };
inline constexpr EnumName<PitchCommandSource> kPitchCommandSourceNames[] = {
    {PitchCommandSource::kThrustDirection, "thrust_direction"},
    {PitchCommandSource::kPlanned, "planned"}};
constexpr std::span<const EnumName<PitchCommandSource>> NamesOf(PitchCommandSource) { return kPitchCommandSourceNames; }

struct TrackingOptions {
  // The gains of the independent implementation perch is checked against (docs/reproduction.md),
  // a pole rule on the nominal vehicle (m = 0.235 kg, I = 0.002 kg m^2), written as the decimals
  // they print as: position loop omega_n = 6 rad/s, zeta = 0.7; attitude loop omega_n = 15 rad/s,
  // zeta = 1. The paper gives no gains.
  double position_gain_Npm = 8.46;          // k_p = m omega_p^2
  double velocity_gain_Nspm = 1.974;        // k_v = 2 zeta_p m omega_p
  double pitch_gain_Nmprad = 0.45;          // k_theta = I omega_a^2
  double pitch_rate_gain_Nmsprad = 0.06;    // k_omega = 2 zeta_a I omega_a
  PitchCommandSource pitch_command = PitchCommandSource::kThrustDirection;
  bool acceleration_feedforward = true;
  bool pitch_accel_feedforward = true;
  bool lag_compensation = true;
  double disturbance_observer_radps = 0.0;  // L; 0: no observer (and no state)
};

// The observer's estimate d_hat = xi + L m v (x and z, N) from its state xi at the measured state.
struct DisturbanceEstimate {
  double x_N = 0.0;
  double z_N = 0.0;
};

class TrackingController : public Controller {
 public:
  // `tick_period_s`: the flight computer's (0: continuous), where the observer's state lives.
  TrackingController(const TrackingOptions& options, ReferenceIndexing indexing, const VehicleParams& nominal,
                     double tick_period_s = 0.0);
  // The law on the reference point at ReferenceTime(indexing, t_s, state, plan), no disturbance estimated.
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override;

  // The observer's state (none when it is off).
  const ControllerStates& States() const override { return states_; }
  ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                  const ControllerMemory& memory) const override;
  void InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                     std::span<double> discrete) const override;
  void MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                        std::span<double> derivative) const override;
  void AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                       std::span<double> next) const override;

  DisturbanceEstimate Estimate(const State& measured, std::span<const double> xi) const;

 private:
  // The law itself, for a reference point already looked up.
  ControlOutput Law(const State& state, const ReferencePoint& reference, const DisturbanceEstimate& estimate) const;
  // The observer's input L m v + F b3 - m g e_z (x and z).
  std::array<double, 2> ObserverInput(const State& measured) const;
  std::span<const double> Xi(const ControllerMemory& memory) const {
    return tick_period_s_ > 0.0 ? memory.discrete : memory.continuous;
  }

  TrackingOptions options_;
  ReferenceIndexing indexing_;
  VehicleParams nominal_;
  double tick_period_s_ = 0.0;
  ControllerStates states_;
};

}  // namespace perch
