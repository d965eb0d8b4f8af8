#include "engine/success.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/format.h"

namespace perch {

std::string UnitOf(Criterion criterion) {
  switch (criterion) {
    case Criterion::kMinNormalSpeed:
    case Criterion::kMaxNormalSpeed:
    case Criterion::kTangentialSpeed: return "m/s";
    case Criterion::kPitch: return "rad";
    case Criterion::kPitchRate: return "rad/s";
    case Criterion::kHeight: return "m";
    case Criterion::kContactTime: return "s";
    case Criterion::kCount: break;
  }
  return "";
}

Status SuccessCriteria::IsValid() const {
  const struct { const char* name; double value; } positive[] = {
      {"max_normal_speed_mps", max_normal_speed_mps}, {"max_tangential_speed_mps", max_tangential_speed_mps},
      {"pitch_tolerance_rad", pitch_tolerance_rad},   {"max_pitch_rate_radps", max_pitch_rate_radps},
      {"height_tolerance_m", height_tolerance_m},     {"max_contact_time_s", max_contact_time_s}};
  for (const auto& p : positive) {
    if (!(p.value > 0.0 && std::isfinite(p.value))) {
      return Status::BadInput(
          ViolatedConstraint(std::string("success.") + p.name, p.value, std::string(p.name) + " > 0"));
    }
  }
  if (!(pitch_tolerance_rad < kMaxPitchToleranceRad)) {
    return Status::BadInput(ViolatedConstraint("success.pitch_tolerance_rad", pitch_tolerance_rad,
                                               "0 < pitch_tolerance_rad < pi/2 (from pi/2 on, a level vehicle passes: "
                                               "no constraint; degrees typed as radians?)"));
  }
  if (!(min_normal_speed_mps >= 0.0 && min_normal_speed_mps < max_normal_speed_mps)) {
    return Status::BadInput(ViolatedConstraint(
        "success.min_normal_speed_mps", min_normal_speed_mps,
        "0 <= min_normal_speed_mps < max_normal_speed_mps (" + FormatDouble(max_normal_speed_mps) + ")"));
  }
  return Status::Ok();
}

Verdict Judge(const SuccessCriteria& criteria, double target_z_m, const Outcome& outcome) {
  Verdict v;
  v.margins.fill(std::numeric_limits<double>::quiet_NaN());
  if (outcome.kind != OutcomeKind::kContact) return v;
  v.contact = true;
  const State& s = outcome.state;
  auto set = [&](Criterion c, double margin) { v.margins[static_cast<std::size_t>(c)] = margin; };
  set(Criterion::kMinNormalSpeed, s[kU] - criteria.min_normal_speed_mps);
  set(Criterion::kMaxNormalSpeed, criteria.max_normal_speed_mps - s[kU]);
  set(Criterion::kTangentialSpeed, criteria.max_tangential_speed_mps - std::abs(s[kW]));
  set(Criterion::kPitch, criteria.pitch_tolerance_rad - std::abs(s[kPitch] - std::numbers::pi / 2.0));
  set(Criterion::kPitchRate, criteria.max_pitch_rate_radps - std::abs(s[kQ]));
  set(Criterion::kHeight, criteria.height_tolerance_m - std::abs(s[kZ] - target_z_m));
  set(Criterion::kContactTime, criteria.max_contact_time_s - outcome.time_s);
  v.success = true;
  for (double m : v.margins) v.success = v.success && m >= 0.0;
  return v;
}

std::uint32_t FailingCriteria(const Verdict& verdict) {
  std::uint32_t failing = 0;
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if (verdict.contact && !(verdict.margins[c] >= 0.0)) failing |= 1u << c;
  }
  return failing;
}

std::string FailureText(OutcomeKind outcome, bool contact, std::uint32_t failing) {
  if (outcome == OutcomeKind::kInvalidSample) return "invalid_sample";
  if (!contact) return "no_contact";
  std::string text;
  for (std::size_t c = 0; c < kCriterionCount; ++c) {
    if ((failing & (1u << c)) == 0) continue;
    if (!text.empty()) text += ';';
    text += ToString(Criterion(c));
  }
  return text;
}

}  // namespace perch
