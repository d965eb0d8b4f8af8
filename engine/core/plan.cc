#include "engine/core/plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/format.h"

namespace perch {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Cubic Hermite interpolation on [0, 1] with end values p0, p1 and end slopes m0, m1 (already
// multiplied by the interval length).
double Hermite(double s, double p0, double m0, double p1, double m1) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

}  // namespace

Status PlanOptions::IsValid() const {
  // Physical bounds of a micro quadrotor's perch (docs/model.md): past them the plan and its
  // contacts are numbers, not flights (wall_x_m = 1e300 gave contacts at nonsense positions).
  // A speed bounds only its upper end here: > 0 is checked where the speed is used, below.
  const struct { const char* name; double value, lo, hi; const char* constraint; } bounded[] = {
      {"plan.time_scale", time_scale, 1.0, kMaxTimeScale,
       "1 <= time_scale <= 100 (T_est cannot be shorter than the bang-bang minimum)"},
      {"plan.initial_speed_mps", initial_speed_mps, -kInfinity, kMaxSpeedMps, "initial_speed_mps <= 50"},
      {"plan.contact_speed_mps", contact_speed_mps, -kInfinity, kMaxSpeedMps, "contact_speed_mps <= 50"},
      {"plan.wall_x_m", wall_x_m, -kMaxDistanceM, kMaxDistanceM, "-100 <= wall_x_m <= 100"},
      {"plan.target_z_m", target_z_m, -kMaxDistanceM, kMaxDistanceM, "-100 <= target_z_m <= 100"},
      {"plan.mechanism_offset_m", mechanism_offset_m, 0.0, kMaxOffsetM, "0 <= mechanism_offset_m <= 1"},
  };
  for (const auto& b : bounded) {
    if (!std::isfinite(b.value)) {
      return Status::BadInput(ViolatedConstraint(b.name, b.value, "finite"));
    }
    if (b.value < b.lo || b.value > b.hi) {
      return Status::BadInput(ViolatedConstraint(b.name, b.value, b.constraint));
    }
  }
  if (speed_specification == SpeedSpecification::kInitialSpeed && initial_speed_mps <= 0.0) {
    return Status::BadInput(ViolatedConstraint("plan.initial_speed_mps", initial_speed_mps, "initial_speed_mps > 0"));
  }
  if (speed_specification == SpeedSpecification::kContactSpeed && contact_speed_mps <= 0.0) {
    return Status::BadInput(ViolatedConstraint("plan.contact_speed_mps", contact_speed_mps, "contact_speed_mps > 0"));
  }
  if (table_intervals < 16 || table_intervals > 1000000) {
    return Status::BadInput(
        ViolatedConstraint("plan.table_intervals", table_intervals, "16 <= table_intervals <= 1000000"));
  }
  return Status::Ok();
}

Plan::Pitch Plan::PitchAt(double t_s) const {
  const double T = duration_s_;
  if (t_s < 0.0) return {0.0, 0.0, 0.0, 0.0};
  if (t_s > T) return {kHalfPi, 0.0, 0.0, 0.0};
  const double s = t_s / T;
  const double s2 = s * s;
  switch (options_.pitch_profile) {
    case PitchProfile::kCubic:
      return {kHalfPi * (3 * s2 - 2 * s2 * s), kHalfPi * (6 * s - 6 * s2) / T,
              kHalfPi * (6 - 12 * s) / (T * T), kHalfPi * -12.0 / (T * T * T)};
    case PitchProfile::kQuintic:
      return {kHalfPi * (10 * s2 * s - 15 * s2 * s2 + 6 * s2 * s2 * s),
              kHalfPi * (30 * s2 - 60 * s2 * s + 30 * s2 * s2) / T,
              kHalfPi * (60 * s - 180 * s2 + 120 * s2 * s) / (T * T),
              kHalfPi * (60 - 360 * s + 360 * s2) / (T * T * T)};
  }
  return {0.0, 0.0, 0.0, 0.0};
}

Status Plan::Build(const VehicleParams& nominal, const PlanOptions& options, Plan* plan) {
  if (Status vehicle = nominal.IsValid(); !vehicle.ok()) return vehicle;
  if (Status checked = options.IsValid(); !checked.ok()) return checked;
  Plan p;
  p.options_ = options;
  p.gravity_mps2_ = nominal.gravity_mps2;
  p.thrust_N_ = nominal.mass_kg * nominal.gravity_mps2;
  // Section 3.2: both nose rotors at F_max, both tail rotors at zero thrust, arm L.
  p.beta_max_radps2_ = 2.0 * nominal.MaxThrustPerRotorN() * nominal.arm_length_m / nominal.inertia_kgm2;
  p.min_flight_time_s_ = std::sqrt(std::numbers::pi / p.beta_max_radps2_);
  p.duration_s_ = options.time_scale * p.min_flight_time_s_;

  const int n = options.table_intervals;
  const double T = p.duration_s_;
  p.time_step_s_ = T / n;
  const double g = nominal.gravity_mps2;
  auto accel = [&](double t, double* ax, double* az) {
    const double theta = p.PitchAt(t).angle;
    *ax = -g * std::sin(theta);  // constant thrust m*g: thrust / m = g
    *az = g * std::cos(theta) - g;
  };

  // The accelerations depend on time only, so the trajectory is U0, W0, x0, z0 plus a fixed
  // response. Integrate it once from zero initial values with fine RK4 sub-steps (quadrature of a
  // smooth integrand: error far below the tabulation's), then shift by the solved initial state.
  p.x_.assign(n + 1, 0.0); p.z_.assign(n + 1, 0.0); p.u_.assign(n + 1, 0.0); p.w_.assign(n + 1, 0.0);
  p.ax_.assign(n + 1, 0.0); p.az_.assign(n + 1, 0.0);
  constexpr int kSubsteps = 8;
  const double h = p.time_step_s_ / kSubsteps;
  double u = 0, w = 0, x = 0, z = 0;
  accel(0.0, &p.ax_[0], &p.az_[0]);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kSubsteps; ++k) {
      const double t = i * p.time_step_s_ + k * h;
      double ax1, az1, ax2, az2, ax4, az4;
      accel(t, &ax1, &az1);
      accel(t + 0.5 * h, &ax2, &az2);
      accel(t + h, &ax4, &az4);
      // RK4 for (x, U) with a = a(t): x gets h*(U + h/6 (a1 + 2 a2)), U gets h/6 (a1 + 4 a2 + a4).
      x += h * (u + h / 6.0 * (ax1 + 2.0 * ax2));
      z += h * (w + h / 6.0 * (az1 + 2.0 * az2));
      u += h / 6.0 * (ax1 + 4.0 * ax2 + ax4);
      w += h / 6.0 * (az1 + 4.0 * az2 + az4);
    }
    p.x_[i + 1] = x; p.z_[i + 1] = z; p.u_[i + 1] = u; p.w_[i + 1] = w;
    accel((i + 1) * p.time_step_s_, &p.ax_[i + 1], &p.az_[i + 1]);
  }
  const double delta_u = u, delta_w = w, drift_x = x, drift_z = z;

  double u0 = options.initial_speed_mps;
  if (options.speed_specification == SpeedSpecification::kContactSpeed) u0 = options.contact_speed_mps - delta_u;
  const double w0 = -delta_w;  // W = 0 at contact
  const double contact_u = u0 + delta_u;
  if (!(contact_u > 0.0)) {
    return Status::BadInput("plan: the planned contact speed would be " + FormatDouble(contact_u) +
                            " m/s with initial speed " + FormatDouble(u0) +
                            " m/s. Violated constraint: contact speed > 0 (the reference must reach the wall)");
  }
  const double contact_x = options.wall_x_m - options.mechanism_offset_m;
  const double x0 = contact_x - (u0 * T + drift_x);
  const double z0 = options.target_z_m - (w0 * T + drift_z);
  for (int i = 0; i <= n; ++i) {
    const double t = i * p.time_step_s_;
    p.x_[i] += x0 + u0 * t;
    p.z_[i] += z0 + w0 * t;
    p.u_[i] += u0;
    p.w_[i] += w0;
  }

  // Inverse map t(x): U > 0 throughout (U decreases monotonically to contact_u > 0), so x(t) is
  // strictly increasing. Newton on the Hermite x(t) from the previous node's solution.
  p.x_step_m_ = (p.x_[n] - p.x_[0]) / n;
  p.t_of_x_.assign(n + 1, 0.0);
  p.dtdx_of_x_.assign(n + 1, 0.0);
  p.start_ = p.Interpolate(0.0);
  p.contact_ = p.Interpolate(T);
  double t = 0.0;
  for (int j = 0; j <= n; ++j) {
    const double target = p.x_[0] + j * p.x_step_m_;
    for (int iter = 0; iter < 50; ++iter) {
      const ReferencePoint r = p.Interpolate(t);
      const double step = (r.x_m - target) / r.u_mps;
      t = std::clamp(t - step, 0.0, T);
      if (std::abs(step) < 1e-15 * T) break;
    }
    p.t_of_x_[j] = t;
    p.dtdx_of_x_[j] = 1.0 / p.Interpolate(t).u_mps;
  }
  p.t_of_x_[0] = 0.0;
  p.t_of_x_[n] = T;
  *plan = std::move(p);
  return Status::Ok();
}

ReferencePoint Plan::Interpolate(double t_s) const {
  const int n = options_.table_intervals;
  const double pos = std::clamp(t_s / time_step_s_, 0.0, static_cast<double>(n));
  const int i = std::min(static_cast<int>(pos), n - 1);
  const double s = pos - i;
  const double h = time_step_s_;
  ReferencePoint r;
  r.time_s = t_s;
  r.x_m = Hermite(s, x_[i], h * u_[i], x_[i + 1], h * u_[i + 1]);
  r.z_m = Hermite(s, z_[i], h * w_[i], z_[i + 1], h * w_[i + 1]);
  r.u_mps = Hermite(s, u_[i], h * ax_[i], u_[i + 1], h * ax_[i + 1]);
  r.w_mps = Hermite(s, w_[i], h * az_[i], w_[i + 1], h * az_[i + 1]);
  const Pitch pitch = PitchAt(t_s);
  // Constant thrust m*g: thrust / m = g.
  r.ax_mps2 = -gravity_mps2_ * std::sin(pitch.angle);
  r.az_mps2 = gravity_mps2_ * std::cos(pitch.angle) - gravity_mps2_;
  r.pitch_rad = pitch.angle;
  r.pitch_rate_radps = pitch.rate;
  r.pitch_accel_radps2 = pitch.accel;
  r.pitch_jerk_radps3 = pitch.jerk;
  r.thrust_N = thrust_N_;
  return r;
}

ReferencePoint Plan::AtTime(double t_s) const {
  if (t_s < 0.0) {
    ReferencePoint r = start_;
    r.time_s = t_s;
    r.x_m += start_.u_mps * t_s;
    r.z_m += start_.w_mps * t_s;
    // start_ holds the profile's one-sided values at t = 0 (the cubic's thetaddot(0) = 6 (pi/2) / T^2);
    // the level-flight extension has none.
    r.pitch_accel_radps2 = 0.0;
    r.pitch_jerk_radps3 = 0.0;
    return r;
  }
  if (t_s > duration_s_) {
    ReferencePoint r = contact_;
    r.time_s = t_s;
    r.x_m += contact_.u_mps * (t_s - duration_s_);
    r.z_m += contact_.w_mps * (t_s - duration_s_);
    r.ax_mps2 = 0.0;
    r.az_mps2 = 0.0;
    // Likewise: the held contact attitude has no pitch acceleration or jerk (contact_ holds the
    // profile's values at T_est, e.g. the cubic's -6 (pi/2) / T^2).
    r.pitch_accel_radps2 = 0.0;
    r.pitch_jerk_radps3 = 0.0;
    return r;
  }
  return Interpolate(t_s);
}

double Plan::TimeAtPosition(double x_m) const {
  if (x_m <= start_.x_m) return (x_m - start_.x_m) / start_.u_mps;
  if (x_m >= contact_.x_m) return duration_s_ + (x_m - contact_.x_m) / contact_.u_mps;
  const int n = options_.table_intervals;
  const double pos = std::clamp((x_m - x_[0]) / x_step_m_, 0.0, static_cast<double>(n));
  const int j = std::min(static_cast<int>(pos), n - 1);
  const double s = pos - j;
  return Hermite(s, t_of_x_[j], x_step_m_ * dtdx_of_x_[j], t_of_x_[j + 1], x_step_m_ * dtdx_of_x_[j + 1]);
}

ReferencePoint Plan::AtPosition(double x_m) const { return AtTime(TimeAtPosition(x_m)); }

State Plan::InitialState(const VehicleParams& nominal) const {
  State s{};
  s[kX] = start_.x_m;
  s[kZ] = start_.z_m;
  s[kPitch] = 0.0;
  s[kU] = start_.u_mps;
  s[kW] = start_.w_mps;
  s[kQ] = 0.0;
  const double hover = nominal.HoverRotorSpeed();
  for (std::size_t i = 0; i < 4; ++i) s[kRotor1 + i] = hover;
  return s;
}

}  // namespace perch
