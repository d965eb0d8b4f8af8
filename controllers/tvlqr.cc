#include "controllers/tvlqr.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "controllers/option_table.h"
#include "controllers/registry.h"
#include "engine/core/ode_integration.h"

namespace perch {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix62 = Eigen::Matrix<double, 6, 2>;

void Linearise(const VehicleParams& v, const ReferencePoint& r, Matrix6* a, Matrix62* b) {
  const double m = v.mass_kg;
  const double thrust = r.thrust_N;
  const double s = std::sin(r.pitch_rad), c = std::cos(r.pitch_rad);
  a->setZero();
  (*a)(0, 3) = 1.0;
  (*a)(1, 4) = 1.0;
  (*a)(2, 5) = 1.0;
  (*a)(3, 2) = -thrust * c / m;
  (*a)(4, 2) = -thrust * s / m;
  b->setZero();
  (*b)(3, 0) = -s / m;
  (*b)(4, 0) = c / m;
  (*b)(5, 1) = 1.0 / v.inertia_kgm2;
}

// -dS/dt = A'S + SA - S B R^-1 B' S + Q, the right-hand side of the backward Riccati flow.
template <typename Derived>
Matrix6 RiccatiFlow(const Matrix6& a, const Matrix62& b, const Eigen::Matrix2d& r_inverse, const Matrix6& q,
                    const Eigen::MatrixBase<Derived>& s) {
  return a.transpose() * s + s * a - s * b * r_inverse * b.transpose() * s + q;
}

// S_inf at the plan's end: the Riccati flow with A and B frozen at T_est, from S = Q until it is
// stationary. The terminal linearisation is stabilisable (the thrust acts on U, the moment on q,
// and pitch couples W), so the flow converges to the stabilising solution; its slowest mode is the
// closed loop's, well under a second, so 60 s of flow leave it at rest to rounding.
Matrix6 InfiniteHorizonCost(const VehicleParams& nominal, const Plan& plan, const Eigen::Matrix2d& r_inverse,
                            const Matrix6& q) {
  Matrix6 a;
  Matrix62 b;
  Linearise(nominal, plan.AtTime(plan.duration_s()), &a, &b);
  OdeRightHandSide frozen = [&](double, const double* y, double* dy) {
    Eigen::Map<Matrix6> ds(dy);
    ds = RiccatiFlow(a, b, r_inverse, q, Eigen::Map<const Matrix6>(y));
    return 0;
  };
  const std::vector<double> start(q.data(), q.data() + 36);
  std::vector<std::vector<double>> out;
  if (Status integrated = IntegrateOde(36, frozen, 0.0, start, {59.0, 60.0}, &out); !integrated.ok()) {
    throw std::runtime_error("TVLQR: the infinite-horizon terminal cost could not be integrated: " +
                             integrated.message);
  }
  const Matrix6 s59 = Eigen::Map<const Matrix6>(out[0].data()), s60 = Eigen::Map<const Matrix6>(out[1].data());
  if (!s60.allFinite() || (s60 - s59).norm() > 1e-8 * s60.norm()) {
    throw std::runtime_error("TVLQR: the infinite-horizon terminal cost did not converge (|S(60 s) - S(59 s)| = " +
                             std::to_string((s60 - s59).norm()) + " against |S| = " + std::to_string(s60.norm()) +
                             "); use terminal_cost: scaled_state_weight");
  }
  return 0.5 * (s60 + s60.transpose());
}

}  // namespace

TvlqrController::TvlqrController(const TvlqrOptions& options, const VehicleParams& nominal, const Plan& plan)
    : options_(options), nominal_(nominal), duration_s_(plan.duration_s()) {
  const double errors[6] = {options.x_error_m, options.z_error_m, options.pitch_error_rad,
                            options.u_error_mps, options.w_error_mps, options.q_error_radps};
  Matrix6 q = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) q(i, i) = 1.0 / (errors[i] * errors[i]);
  Eigen::Matrix2d r_inverse = Eigen::Matrix2d::Zero();
  r_inverse(0, 0) = options.thrust_deviation_N * options.thrust_deviation_N;
  r_inverse(1, 1) = options.moment_deviation_Nm * options.moment_deviation_Nm;
  const Matrix6 q_final = options.terminal_cost == TerminalCost::kInfiniteHorizon
                              ? InfiniteHorizonCost(nominal_, plan, r_inverse, q)
                              : Matrix6(options.terminal_weight_scale * q);

  // Backward in time as forward in tau = T - t: dS/dtau = A'S + SA - S B R^-1 B' S + Q.
  const double T = duration_s_;
  OdeRightHandSide riccati = [&](double tau, const double* y, double* dy) {
    Matrix6 a;
    Matrix62 b;
    Linearise(nominal_, plan.AtTime(T - tau), &a, &b);
    const Eigen::Map<const Matrix6> s(y);
    Eigen::Map<Matrix6> ds(dy);
    ds = RiccatiFlow(a, b, r_inverse, q, s);
    return 0;
  };
  const int n = options.gain_intervals;
  std::vector<double> taus(n + 1);
  for (int k = 0; k <= n; ++k) taus[k] = T * k / n;
  std::vector<double> s0(q_final.data(), q_final.data() + 36);
  std::vector<std::vector<double>> solution;
  if (Status integrated = IntegrateOde(36, riccati, 0.0, s0, taus, &solution); !integrated.ok()) {
    throw std::runtime_error("TVLQR: the Riccati equation could not be integrated: " + integrated.message);
  }
  gains_.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = T - taus[k];
    Matrix6 a;
    Matrix62 b;
    Linearise(nominal_, plan.AtTime(t), &a, &b);
    Matrix6 s = Eigen::Map<const Matrix6>(solution[k].data());
    s = 0.5 * (s + s.transpose());  // symmetric by construction; remove integration asymmetry
    const Eigen::Matrix<double, 2, 6> gain = r_inverse * b.transpose() * s;
    Gain& g = gains_[n - k];  // stored by increasing t
    for (int row = 0; row < 2; ++row) {
      for (int col = 0; col < 6; ++col) g[row * 6 + col] = gain(row, col);
    }
  }
}

TvlqrController::Gain TvlqrController::GainAt(double t_s) const {
  // Cubic Hermite with finite-difference slopes (Catmull-Rom on the uniform grid): C1 in time, so
  // the closed loop's right-hand side has no kink at every table node for the integrator to resolve.
  const int n = options_.gain_intervals;
  const double pos = std::clamp(t_s / duration_s_ * n, 0.0, static_cast<double>(n));
  const int k = std::min(static_cast<int>(pos), n - 1);
  const double s = pos - k, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const Gain& g0 = gains_[k];
  const Gain& g1 = gains_[k + 1];
  const Gain& before = gains_[std::max(k - 1, 0)];
  const Gain& after = gains_[std::min(k + 2, n)];
  Gain g;
  for (std::size_t i = 0; i < g.size(); ++i) {
    // Slopes per interval; one-sided at the table's ends.
    const double slope0 = k > 0 ? 0.5 * (g1[i] - before[i]) : g1[i] - g0[i];
    const double slope1 = k + 2 <= n ? 0.5 * (after[i] - g0[i]) : g1[i] - g0[i];
    g[i] = h00 * g0[i] + h10 * slope0 + h01 * g1[i] + h11 * slope1;
  }
  return g;
}

double TvlqrController::ReferenceTimeAt(double t_s, const State& state, const Plan& plan) const {
  const double t_ref = ReferenceTime(options_.indexing, t_s, state, plan);
  // Position-indexed, once the clock is past T_est: the goal's regulator (the plan's end point with
  // the gain there) until the vehicle is past the plan's end x. Following t(x) instead lets the
  // reference walk back along the plan when a late vehicle stalls short of the wall and drifts back
  // (its pitch reference falls, the vehicle tumbles: sample 181 of paper_mc, contact 4.2e-3 m/s off
  // at the default tolerance). The jump at T_est falls on the simulator's restart there.
  if (options_.indexing == ReferenceIndexing::kPosition && t_s >= duration_s_) return std::max(t_ref, duration_s_);
  return t_ref;
}

ControlOutput TvlqrController::Compute(double t_s, const State& state, const Plan& plan) const {
  const double t_ref = ReferenceTimeAt(t_s, state, plan);
  ControlOutput out;
  out.reference = plan.AtTime(t_ref);
  const ReferencePoint& r = out.reference;
  const double e[6] = {state[kX] - r.x_m,        state[kZ] - r.z_m, state[kPitch] - r.pitch_rad,
                       state[kU] - r.u_mps,      state[kW] - r.w_mps, state[kQ] - r.pitch_rate_radps};
  const Gain g = GainAt(t_ref);
  double thrust = r.thrust_N, moment = nominal_.inertia_kgm2 * r.pitch_accel_radps2;
  if (options_.lag_compensation) moment += nominal_.inertia_kgm2 * r.pitch_jerk_radps3 / nominal_.motor_gain_per_s;
  for (int i = 0; i < 6; ++i) {
    thrust -= g[i] * e[i];
    moment -= g[6 + i] * e[i];
  }
  out.command = {thrust, moment};
  out.pitch_command_rad = r.pitch_rad;
  return out;
}

namespace {

// TVLQR's options with their units and meanings (docs/study-format.md; docs/controllers.md gives
// the why): Bryson's rule takes Q_ii = 1 / error^2 and R_jj = 1 / deviation^2.
const std::vector<OptionRow<TvlqrOptions>>& TvlqrOptionTable() {
  using O = TvlqrOptions;
  static const std::vector<OptionRow<O>> table = {
      {"indexing", "", "the reference time: time, or position (the planned point at the vehicle's x, as mod)",
       AsIs(&O::indexing)},
      {"terminal_cost", "",
       "S(T_est): infinite_horizon (the algebraic Riccati solution at the plan's end; contact speeds to about "
       "1e-4 m/s at the default solver tolerance) or scaled_state_weight (terminal_weight_scale * Q; with the "
       "default scale 10 a gain spike at T_est and contact speeds 2e-3 m/s off)",
       AsIs(&O::terminal_cost)},
      {"x_error_m", "m", "acceptable x error (Bryson's rule)", AboveZero(&O::x_error_m)},
      {"z_error_m", "m", "acceptable z error (Bryson's rule)", AboveZero(&O::z_error_m)},
      {"pitch_error_rad", "rad", "acceptable pitch error (Bryson's rule)", AboveZero(&O::pitch_error_rad)},
      {"u_error_mps", "m/s", "acceptable U error (Bryson's rule)", AboveZero(&O::u_error_mps)},
      {"w_error_mps", "m/s", "acceptable W error (Bryson's rule)", AboveZero(&O::w_error_mps)},
      {"q_error_radps", "rad/s", "acceptable pitch-rate error (Bryson's rule)", AboveZero(&O::q_error_radps)},
      {"thrust_deviation_N", "N", "acceptable thrust deviation from the plan's (Bryson's rule)",
       AboveZero(&O::thrust_deviation_N)},
      {"moment_deviation_Nm", "N m", "acceptable moment deviation from the plan's (Bryson's rule)",
       AboveZero(&O::moment_deviation_Nm)},
      {"terminal_weight_scale", "", "Q_f = terminal_weight_scale * Q (with terminal_cost: scaled_state_weight)",
       AboveZero(&O::terminal_weight_scale)},
      {"gain_intervals", "", "intervals of the gain table K(t) over [0, T_est]", Within(&O::gain_intervals, 10, 100000)},
      {"lag_compensation", "", "adds I thetadddot_d / k_m to the moment: a lead through the motor lag",
       AsIs(&O::lag_compensation)},
      {"max_relative_tolerance", "",
       "the solver's relative tolerance for this law's runs at most (0: the study's simulation.solver.relative_tolerance)",
       AtLeastZero(&O::max_relative_tolerance)},
  };
  return table;
}

std::unique_ptr<Controller> MakeTvlqr(const ControllerContext& context, ConfigMap& options) {
  TvlqrOptions o;
  ReadOptions(options, TvlqrOptionTable(), &o);
  if (context.plan == nullptr) options.Fail("type", "tvlqr needs the study's plan");
  try {
    return std::make_unique<TvlqrController>(o, context.nominal, *context.plan);
  } catch (const std::runtime_error& e) {
    options.Fail("type", e.what());
  }
}

}  // namespace

PERCH_REGISTER_CONTROLLER("tvlqr", MakeTvlqr);

}  // namespace perch
