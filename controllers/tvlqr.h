// Time-varying LQR (TVLQR) about the nominal perching plan, in a time-indexed and a
// position-indexed form, as in LQR-based perching work (Moore, Cory and Tedrake, "Robust post-stall
// perching with a simple fixed-wing glider using LQR-Trees", 2014). The rigid-body part of
// engine/core/model.h is linearised along the plan (state e = (x, z, theta, U, W, q) minus the
// reference, input (thrust, moment) minus the plan's (m g, I thetaddot_d)):
//   A(t): dx/dU = dz/dW = dtheta/dq = 1, dU'/dtheta = -(F/m) cos theta_d, dW'/dtheta = -(F/m) sin theta_d
//   B(t): dU'/dF = -sin theta_d / m, dW'/dF = cos theta_d / m, dq'/dM = 1 / I
// and the Riccati equation -dS/dt = A'S + SA - S B R^-1 B' S + Q, S(T_est) = Q_f, is integrated
// backward with CVODES (BDF) once per study; K(t) = R^-1 B' S(t) is tabulated on the plan's time
// grid. The command is u = u_d - K(t*) e, with t* = t (indexing: time) or t* = t(x) (indexing:
// position, the Mod idea: the x error is then zero and the gains follow the vehicle's progress;
// controllers/reference_indexing.h), and position-indexed once the clock is past T_est,
// t* = max(t(x), T_est): the goal's regulator, as LQR-trees hold the goal's LQR, instead of a
// reference that walks back along the plan when a late vehicle stalls short of the wall. The motor
// lag is not in the LQR model; as in the tracking law (controllers/tracking.h), lag_compensation
// adds I thetadddot_d / k_m.
// Weights default to Bryson's rule (Q_ii = 1 / acceptable error^2) with the tolerances below.
// The terminal cost S(T_est) is by default S_inf, the algebraic Riccati equation's stabilising
// solution at the plan's end (as LQR-trees take S at the goal from the time-invariant LQR there),
// or with terminal_cost: scaled_state_weight Q_f = terminal_weight_scale * Q. The gain at T_est is
// held after it, and Q_f = 10 Q makes it a spike (K_thrust,U = -1064 N per m/s): rotor commands
// rail to rail and contact speeds 1.6e-3 (LQR) and 2.7e-4 m/s (LQR-x) off even at the capped
// tolerance. With S_inf the saturating loop, not the gains' table, sets the error: 1.05e-4 m/s
// (LQR) and 9.6e-5 (LQR-x) at the study's default rtol 1e-6, so the law caps its runs' tolerance
// (max_relative_tolerance 2.5e-7, Controller::RelativeToleranceCap): 2.42e-5 and 3.19e-5 m/s on
// the benchmark's 256 samples (docs/performance.md, "TVLQR and the accuracy target", which also
// gives the success rates: S_inf halves the untuned rate on paper_mc).
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "controllers/controller.h"
#include "controllers/reference_indexing.h"
#include "engine/core/enum_names.h"
#include "engine/core/vehicle.h"

namespace perch {

// What S(T_est) is.
enum class TerminalCost {
  kScaledStateWeight,  // Q_f = terminal_weight_scale * Q: a gain spike at T_est, contact speeds 2e-3 m/s off
  kInfiniteHorizon,    // S_inf: A'S + SA - S B R^-1 B' S + Q = 0 with A, B at T_est (the default)
};
inline constexpr EnumName<TerminalCost> kTerminalCostNames[] = {
    {TerminalCost::kScaledStateWeight, "scaled_state_weight"},
    {TerminalCost::kInfiniteHorizon, "infinite_horizon"}};
constexpr std::span<const EnumName<TerminalCost>> NamesOf(TerminalCost) { return kTerminalCostNames; }

struct TvlqrOptions {
  ReferenceIndexing indexing = ReferenceIndexing::kTime;
  // Bryson's rule: acceptable errors (state) and input deviations.
  double x_error_m = 0.05, z_error_m = 0.02, pitch_error_rad = 0.05;
  double u_error_mps = 0.2, w_error_mps = 0.1, q_error_radps = 0.5;
  double thrust_deviation_N = 1.0, moment_deviation_Nm = 0.05;
  TerminalCost terminal_cost = TerminalCost::kInfiniteHorizon;
  double terminal_weight_scale = 10.0;  // Q_f = scale * Q, with terminal_cost: scaled_state_weight
  int gain_intervals = 400;             // tabulation of K(t) over [0, T_est]
  bool lag_compensation = true;
  // Its runs' solver tolerance at most (0: the study's): the saturating terminal gains need more
  // than the default 1e-6 to meet the 1e-4 m/s target (docs/performance.md has the measurement).
  double max_relative_tolerance = 2.5e-7;
};

class TvlqrController : public Controller {
 public:
  // Solves the Riccati equation; throws std::runtime_error when CVODES fails.
  TvlqrController(const TvlqrOptions& options, const VehicleParams& nominal, const Plan& plan);
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override;
  double RelativeToleranceCap() const override { return options_.max_relative_tolerance; }

  using Gain = std::array<double, 12>;  // row-major 2 x 6: thrust row, moment row
  Gain GainAt(double t_s) const;        // clamped to [0, T_est]
  // The plan time of the reference and the gain: t or t(x) (indexing), and with position indexing
  // max(t(x), T_est) once t >= T_est (the goal's regulator after the plan's end).
  double ReferenceTimeAt(double t_s, const State& state, const Plan& plan) const;

 private:
  TvlqrOptions options_;
  VehicleParams nominal_;
  double duration_s_ = 0;
  std::vector<Gain> gains_;  // at t_k = k T_est / gain_intervals
};

}  // namespace perch
