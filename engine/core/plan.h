// The open-loop perching plan of the paper's section 3: flight-time estimate, pitch profile,
// constant thrust m*g, the initial state solved so that the reference meets the wall at the target
// with W = 0, and the reference itself, tabulated once and queried by time or by position in O(1).
#pragma once

#include <string>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/core/model.h"
#include "engine/core/status.h"
#include "engine/core/vehicle.h"

namespace perch {

enum class PitchProfile {
  kCubic,    // theta = pi/2 (3 s^2 - 2 s^3): zero rate at both ends (the paper's spline)
  kQuintic,  // theta = pi/2 (10 s^3 - 15 s^4 + 6 s^5): zero rate and acceleration at both ends
};
inline constexpr EnumName<PitchProfile> kPitchProfileNames[] = {{PitchProfile::kCubic, "cubic"},
                                                                 {PitchProfile::kQuintic, "quintic"}};
constexpr std::span<const EnumName<PitchProfile>> NamesOf(PitchProfile) { return kPitchProfileNames; }

// Which speed the plan is given: the initial horizontal speed U0 (the paper's nominal, 3 m/s), or
// the desired contact speed, from which U0 is solved.
enum class SpeedSpecification { kInitialSpeed, kContactSpeed };
inline constexpr EnumName<SpeedSpecification> kSpeedSpecificationNames[] = {
    {SpeedSpecification::kInitialSpeed, "initial_speed"}, {SpeedSpecification::kContactSpeed, "contact_speed"}};
constexpr std::span<const EnumName<SpeedSpecification>> NamesOf(SpeedSpecification) { return kSpeedSpecificationNames; }

// Bounds a micro quadrotor's perch can have (PlanOptions::IsValid; docs/model.md).
inline constexpr double kMaxTimeScale = 100.0;  // T_est = 100 T_min: tens of seconds
inline constexpr double kMaxSpeedMps = 50.0;    // initial and contact speed
inline constexpr double kMaxDistanceM = 100.0;  // |wall_x_m|, |target_z_m|
inline constexpr double kMaxOffsetM = 1.0;      // mechanism_offset_m

struct PlanOptions {
  double time_scale = 2.0;  // S in T_est = S * sqrt(pi / beta_max)
  PitchProfile pitch_profile = PitchProfile::kCubic;
  SpeedSpecification speed_specification = SpeedSpecification::kInitialSpeed;
  double initial_speed_mps = 3.0;   // used when speed_specification = kInitialSpeed
  double contact_speed_mps = 0.66;  // used when speed_specification = kContactSpeed
  double wall_x_m = 0.0;            // the wall plane
  double target_z_m = 0.0;          // height of the perching point on the wall
  double mechanism_offset_m = 0.0;  // pad distance ahead of the centre of mass at theta = pi/2
  int table_intervals = 2000;       // tabulation resolution of the reference (cubic Hermite)

  Status IsValid() const;  // kBadInput
};

// One point of the reference trajectory (all in the ground frame of engine/core/model.h).
struct ReferencePoint {
  double time_s = 0;
  double x_m = 0, z_m = 0;
  double u_mps = 0, w_mps = 0;
  double ax_mps2 = 0, az_mps2 = 0;
  double pitch_rad = 0, pitch_rate_radps = 0, pitch_accel_radps2 = 0, pitch_jerk_radps3 = 0;
  double thrust_N = 0;
};

// The plan is computed once per study from the nominal vehicle; it is immutable and shared by all
// workers. Outside [0, T_est] the reference is extended as follows (tested):
//   * t < 0: level flight at the initial velocity (theta = 0, zero rates, zero acceleration),
//     which is exactly what thrust m*g at theta = 0 gives;
//   * t > T_est: the contact attitude held (theta = pi/2, zero rates) and the contact velocity
//     continued at zero acceleration into the wall plane, i.e. "keep going as planned at contact".
// By position, x before the start maps to t < 0 and x past the contact point to t > T_est along the
// same extensions, so AtPosition(x) = AtTime(t(x)) everywhere.
class Plan {
 public:
  // kBadInput when the vehicle or options are invalid or the plan is infeasible (e.g. a contact
  // speed <= 0, which would never reach the wall); *plan is set only on success.
  static Status Build(const VehicleParams& nominal, const PlanOptions& options, Plan* plan);

  ReferencePoint AtTime(double t_s) const;
  ReferencePoint AtPosition(double x_m) const;
  // Planned time at which the reference passes horizontal position x_m.
  double TimeAtPosition(double x_m) const;

  double max_pitch_accel_radps2() const { return beta_max_radps2_; }   // beta_max = 2 F_max L / I
  double min_flight_time_s() const { return min_flight_time_s_; }      // T = sqrt(pi / beta_max)
  double duration_s() const { return duration_s_; }                    // T_est = S * T
  const ReferencePoint& start() const { return start_; }
  const ReferencePoint& contact() const { return contact_; }
  const PlanOptions& options() const { return options_; }
  // The planned initial state: the reference's start, rotors at hover.
  State InitialState(const VehicleParams& nominal) const;

 private:
  struct Pitch { double angle, rate, accel, jerk; };
  Pitch PitchAt(double t_s) const;
  ReferencePoint Interpolate(double t_s) const;

  PlanOptions options_;
  double gravity_mps2_ = 0, thrust_N_ = 0;
  double beta_max_radps2_ = 0, min_flight_time_s_ = 0, duration_s_ = 0;
  ReferencePoint start_, contact_;
  // Reference tabulated at uniform time nodes: x, z, U, W (cubic Hermite with exact derivatives).
  double time_step_s_ = 0;
  std::vector<double> x_, z_, u_, w_, ax_, az_;
  // Inverse map t(x) tabulated at uniform x nodes (cubic Hermite with dt/dx = 1 / U).
  double x_step_m_ = 0;
  std::vector<double> t_of_x_, dtdx_of_x_;
};

}  // namespace perch
