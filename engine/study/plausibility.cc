#include "engine/study/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/core/format.h"

namespace perch {

double Reach::Magnitude() const { return std::max(std::abs(lo), std::abs(hi)); }

Reach ReachOf(const Distribution& d) {
  switch (d.kind) {
    case DistributionKind::kFixed:
      return {d.value, d.value};
    case DistributionKind::kUniform:
      return {d.min, d.max};
    case DistributionKind::kNormal:
      return {d.mean - kReachStddevs * d.stddev, d.mean + kReachStddevs * d.stddev};
    case DistributionKind::kTruncatedNormal:
      return {std::max(d.min, d.mean - kReachStddevs * d.stddev), std::min(d.max, d.mean + kReachStddevs * d.stddev)};
  }
  return {d.SupportMin(), d.SupportMax()};
}

namespace {

std::string ShowReach(const Reach& r) {
  if (r.lo == r.hi) return FormatDouble(r.lo);
  // Appended, not "[" + ...: GCC 12 warns (-Wrestrict, a false positive) on a literal + string here.
  std::string text = FormatDouble(r.lo);
  text.insert(0, 1, '[');
  return text + ", " + FormatDouble(r.hi) + "]";
}

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

// One initial-state error as the study gives it: where (the key path), and the range it reaches.
struct InitialError {
  std::string path;
  PerturbationTarget target;
  Reach reach;
};

std::vector<InitialError> InitialErrors(const Study& study) {
  std::vector<InitialError> errors;
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    errors.push_back({"monte_carlo.perturbations." + ToString(p.target), p.target, ReachOf(p.distribution)});
  }
  for (std::size_t i = 0; i < study.sweep.axes.size(); ++i) {
    const SweepAxis& a = study.sweep.axes[i];
    if (a.sets_controller_option()) continue;
    errors.push_back({"sweep.axes[" + std::to_string(i) + "] (" + ToString(a.target) + ")", a.target, {a.min, a.max}});
  }
  for (const Case& c : study.cases) {
    for (PerturbationTarget t : {PerturbationTarget::kX0, PerturbationTarget::kZ0, PerturbationTarget::kU0}) {
      const double value = c.perturbation[static_cast<std::size_t>(t)];
      if (value != 0.0) errors.push_back({"case " + c.name + " " + ToString(t), t, {value, value}});
    }
  }
  return errors;
}

// The vehicle's pitch inertia is carried mostly by its rotors and motors, at the arm's end: four point
// masses at distance L give sqrt(I/m) = L / sqrt(2) (0.71 L), a body at the centre lowers it, a frame or
// guard reaching past the rotors raises it. Below L / 4 the rotors would carry under 1/8 of the mass;
// above 2.5 L the mass would sit beyond the propeller tips. The paper's vehicle: 0.0923 m = 1.23 L.
// A mass typed in grams (235 for 0.235 kg) gives 0.0029 m = 0.039 L.
void WarnGyration(const VehicleParams& v, std::vector<std::string>* lines) {
  const double gyration = std::sqrt(v.inertia_kgm2 / v.mass_kg);
  const double ratio = gyration / v.arm_length_m;
  if (ratio >= kMinGyrationOverArm && ratio <= kMaxGyrationOverArm) return;
  lines->push_back("radius of gyration sqrt(inertia_kgm2 / mass_kg) = " + Fixed(gyration, 4) + " m = " +
                   Fixed(ratio, 3) + " x arm_length_m (" + FormatDouble(v.arm_length_m) +
                   " m): implausible for a quadrotor, whose rotors at the arm's end give about 0.71 x the arm "
                   "(expected " + FormatDouble(kMinGyrationOverArm) + " to " + FormatDouble(kMaxGyrationOverArm) +
                   "); is a value in the wrong unit (grams for kg, g m^2 for kg m^2, mm for m)?");
}

// A perching pitch-up of a quadrotor takes tenths of a second (the paper's: T_est = 0.40 s), limited by
// its thrust and inertia and by motors whose lag is tens of milliseconds (1 / motor_gain_per_s = 50 ms by
// default). A plan shorter than 50 ms comes from a beta_max no vehicle has.
void WarnManoeuvre(const Study& study, std::vector<std::string>* lines) {
  const Plan& plan = study.plan;
  if (plan.duration_s() >= kMinManoeuvreSeconds) return;
  lines->push_back("the plan's manoeuvre time T_est = " + Fixed(plan.duration_s() * 1e3, 1) +
                   " ms (beta_max = 2 F_max L / I = " + Fixed(plan.max_pitch_accel_radps2(), 0) +
                   " rad/s^2): a quadrotor's pitch-up takes tenths of a second, and its motors' lag "
                   "1 / motor_gain_per_s = " + Fixed(1e3 / study.vehicle.motor_gain_per_s, 1) +
                   " ms (expected T_est >= " + Fixed(kMinManoeuvreSeconds * 1e3, 0) + " ms); check the vehicle's units");
}

// An initial-state error as large as the approach itself: the sample starts at or past the wall
// (x0_m), as far off the target height as it is from the wall (z0_m), or at rest or flying away
// (u0_mps reaching the planned initial speed).
void WarnInitialErrors(const Study& study, std::vector<std::string>* lines) {
  const double approach = std::abs(study.plan_options.wall_x_m - study.plan.start().x_m);
  const double speed = std::abs(study.plan.start().u_mps);
  for (const InitialError& e : InitialErrors(study)) {
    const double magnitude = e.reach.Magnitude();
    if ((e.target == PerturbationTarget::kX0 || e.target == PerturbationTarget::kZ0) && magnitude >= approach) {
      lines->push_back(e.path + " reaches " + ShowReach(e.reach) + " m: an error box as large as the approach "
                       "distance " + Fixed(approach, 4) + " m (from the plan's start to the wall); is it in the "
                       "wrong unit (cm, mm)?");
    }
    if (e.target == PerturbationTarget::kU0 && magnitude >= speed) {
      lines->push_back(e.path + " reaches " + ShowReach(e.reach) + " m/s: as large as the planned initial speed U0 = " +
                       Fixed(speed, 4) + " m/s, so a sample can start at rest or flying away from the wall");
    }
  }
}

}  // namespace

Status CheckInitialPitchError(const Distribution& d, const std::string& path) {
  const Reach reach = ReachOf(d);
  if (reach.Magnitude() < std::numbers::pi / 2.0) return Status::Ok();
  return Status::BadInput(path + " = " + d.ToString() + " reaches " + ShowReach(reach) +
                          " rad. Violated constraint: |pitch0_rad| < pi/2 (1.5708) over its reach (a normal's mean "
                          "+- 3 stddev): beyond it the vehicle starts with its thrust sideways or down, not on a "
                          "perching approach (degrees typed as radians?)");
}

Status CheckCaseInitialPitch(const Case& c) {
  const double pitch = c.perturbation[static_cast<std::size_t>(PerturbationTarget::kPitch0)];
  if (std::abs(pitch) < std::numbers::pi / 2.0) return Status::Ok();
  return Status::BadInput("case " + c.name + " pitch0_rad = " + FormatDouble(pitch) +
                          ". Violated constraint: |pitch0_rad| < pi/2 (1.5708): beyond it the vehicle starts with its "
                          "thrust sideways or down, not on a perching approach (degrees typed as radians?)");
}

std::vector<std::string> PlausibilityWarnings(const Study& study) {
  std::vector<std::string> lines;
  WarnGyration(study.vehicle, &lines);
  WarnManoeuvre(study, &lines);
  WarnInitialErrors(study, &lines);
  return lines;
}

}  // namespace perch
