#include "engine/core/wind.h"

#include <cmath>
#include <numbers>

#include "engine/core/format.h"

namespace perch {

bool Wind::IsCalm() const {
  return steady.u_mps == 0.0 && steady.w_mps == 0.0 &&
         (gust_duration_s == 0.0 || (gust_peak.u_mps == 0.0 && gust_peak.w_mps == 0.0));
}

AirVelocity Wind::At(double t_s) const {
  AirVelocity v = steady;
  if (gust_duration_s > 0.0 && t_s > gust_start_s && t_s < gust_start_s + gust_duration_s) {
    const double shape = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (t_s - gust_start_s) / gust_duration_s));
    v.u_mps += gust_peak.u_mps * shape;
    v.w_mps += gust_peak.w_mps * shape;
  }
  return v;
}

Status Wind::IsValid() const {
  const struct { const char* name; double value; } values[] = {
      {"wind_u_mps", steady.u_mps},       {"wind_w_mps", steady.w_mps},     {"gust_u_mps", gust_peak.u_mps},
      {"gust_w_mps", gust_peak.w_mps},    {"gust_start_s", gust_start_s}, {"gust_duration_s", gust_duration_s}};
  for (const auto& v : values) {
    if (!std::isfinite(v.value)) {
      return Status::BadInput(ViolatedConstraint(v.name, v.value, "finite"));
    }
  }
  if (gust_duration_s < 0.0) {
    return Status::BadInput(
        ViolatedConstraint("gust_duration_s", gust_duration_s, "gust_duration_s >= 0 (0: no gust)"));
  }
  return Status::Ok();
}

}  // namespace perch
