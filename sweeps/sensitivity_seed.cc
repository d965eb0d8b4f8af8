#include "sweeps/sensitivity_seed.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>

namespace perch {
namespace {

// One linear side of a criterion's margin: tolerance - sign * (y[quantity] - centre), >= 0 passes.
// The same arithmetic as Judge (engine/success.cc), so a side is bit-equal to the margin where the
// side is the smaller one.
struct Side {
  std::size_t quantity;
  double centre, tolerance, sign;
};

std::vector<Side> MarginSides(const SuccessCriteria& c, double target_z_m) {
  const double level = std::numbers::pi / 2.0;
  return {
      {0, c.min_normal_speed_mps, 0.0, -1.0},  // U - U_min
      {0, c.max_normal_speed_mps, 0.0, +1.0},  // U_max - U
      {1, 0.0, c.max_tangential_speed_mps, +1.0}, {1, 0.0, c.max_tangential_speed_mps, -1.0},
      {2, level, c.pitch_tolerance_rad, +1.0},    {2, level, c.pitch_tolerance_rad, -1.0},
      {3, 0.0, c.max_pitch_rate_radps, +1.0},     {3, 0.0, c.max_pitch_rate_radps, -1.0},
      {4, target_z_m, c.height_tolerance_m, +1.0}, {4, target_z_m, c.height_tolerance_m, -1.0},
      {5, c.max_contact_time_s, 0.0, +1.0},    // t_max - t
  };
}

}  // namespace

ContactValues LinearContactModel::At(const std::array<double, 2>& axis_values) const {
  ContactValues y = nominal;
  for (std::size_t a = 0; a < columns.size() && a < 2; ++a) {
    for (std::size_t i = 0; i < kContactQuantityCount; ++i) y[i] += columns[a][i] * axis_values[a];
  }
  return y;
}

bool LinearBoundaryCrosses(const LinearContactModel& model, const SuccessCriteria& criteria, double target_z_m,
                           const std::vector<std::array<double, 2>>& corners) {
  if (corners.empty()) return false;
  const std::vector<Side> sides = MarginSides(criteria, target_z_m);
  auto value = [&](const Side& side, const std::array<double, 2>& point) {
    const auto y = model.At(point);
    return side.tolerance - side.sign * (y[side.quantity] - side.centre);
  };
  // Inside: every corner passes every side (the region and the square are both convex).
  bool inside = true;
  for (const Side& side : sides) {
    for (const auto& c : corners) inside = inside && value(side, c) >= 0.0;
  }
  if (inside) return false;
  // Disjoint or not: clip the square by each side's half-plane (Sutherland-Hodgman; a 1-D
  // segment is the two-vertex polygon A -> B -> A). Any point left means the region meets it.
  std::vector<std::array<double, 2>> polygon = corners;
  for (const Side& side : sides) {
    std::vector<std::array<double, 2>> clipped;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const auto& a = polygon[i];
      const auto& b = polygon[(i + 1) % polygon.size()];
      const double fa = value(side, a), fb = value(side, b);
      if (fa >= 0.0) clipped.push_back(a);
      if ((fa >= 0.0) != (fb >= 0.0)) {
        const double t = fa / (fa - fb);
        clipped.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
    }
    polygon = std::move(clipped);
    if (polygon.empty()) return false;
  }
  return true;
}

SensitivitySeed BuildSensitivitySeed(const Study& study, const Grid& grid) {
  const auto start = std::chrono::steady_clock::now();
  SensitivitySeed seed;
  std::vector<PerturbationTarget> parameters;
  for (const SweepAxis& a : grid.axes()) parameters.push_back(a.target);
  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    ContactSensitivity sensitivity;
    std::string error;
    bool ok = false;
    try {
      const Status computed = ComputeContactSensitivity(study, k, parameters, &sensitivity);
      ok = computed.ok();
      error = computed.message;
    } catch (const std::exception& e) {
      error = e.what();
    }
    LinearContactModel model;
    if (ok) {
      model.nominal = ContactQuantities(sensitivity.nominal);
      model.columns = sensitivity.columns;
      bool finite = model.columns.size() == parameters.size();
      for (double v : model.nominal) finite = finite && std::isfinite(v);
      for (const auto& column : model.columns) {
        for (double v : column) finite = finite && std::isfinite(v);
      }
      if (!finite) {
        ok = false;
        error = "the contact sensitivities are not finite";
      }
    } else if (error.empty()) {
      error = "the sensitivity run failed";
    }
    if (ok) {
      seed.models.push_back(std::move(model));
      seed.notes.emplace_back();
    } else {
      seed.models.emplace_back(std::nullopt);
      seed.notes.push_back(error);
    }
  }
  seed.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return seed;
}

}  // namespace perch
