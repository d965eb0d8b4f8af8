#include "engine/study/tune_spec.h"

#include <algorithm>
#include <cmath>

namespace perch {

std::vector<std::string> DefaultTuneKeys(const std::string& type) {
  if (type == "gtc" || type == "mod") {
    return {"position_gain_Npm", "velocity_gain_Nspm", "pitch_gain_Nmprad", "pitch_rate_gain_Nmsprad"};
  }
  if (type == "tvlqr") {
    return {"x_error_m", "z_error_m", "pitch_error_rad", "u_error_mps", "w_error_mps", "q_error_radps",
            "thrust_deviation_N"};
  }
  return {};
}

std::array<double, kCriterionCount> MarginScales(const SuccessCriteria& c, MarginScale scale) {
  std::array<double, kCriterionCount> s{};
  s.fill(1.0);
  if (scale == MarginScale::kNone) return s;
  const double speed_half_width = 0.5 * (c.max_normal_speed_mps - c.min_normal_speed_mps);
  s[static_cast<std::size_t>(Criterion::kMinNormalSpeed)] = speed_half_width;
  s[static_cast<std::size_t>(Criterion::kMaxNormalSpeed)] = speed_half_width;
  s[static_cast<std::size_t>(Criterion::kTangentialSpeed)] = c.max_tangential_speed_mps;
  s[static_cast<std::size_t>(Criterion::kPitch)] = c.pitch_tolerance_rad;
  s[static_cast<std::size_t>(Criterion::kPitchRate)] = c.max_pitch_rate_radps;
  s[static_cast<std::size_t>(Criterion::kHeight)] = c.height_tolerance_m;
  s[static_cast<std::size_t>(Criterion::kContactTime)] = c.max_contact_time_s;
  return s;
}

double SurrogateTerm(const Verdict& verdict, const std::array<double, kCriterionCount>& scales,
                     const TuneSpec& tune) {
  double smallest = tune.no_contact_margin;
  if (verdict.contact) {
    smallest = verdict.margins[0] / scales[0];
    for (std::size_t c = 1; c < kCriterionCount; ++c) smallest = std::min(smallest, verdict.margins[c] / scales[c]);
  }
  return 1.0 / (1.0 + std::exp(-smallest / tune.temperature));
}

}  // namespace perch
