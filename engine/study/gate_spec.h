// The `gate:` section of a study: how `perch gate` judges a controller change (the significance of
// the success-rate tests, a practical margin, the contact-envelope quantiles and their tolerances,
// the allowed rise in solver failures, and an optional reference/candidate pair for A/B gating in
// one run). Only the judging lives here; reports/gate/gate.h does the comparison and
// engine/study/section_readers.cc reads the section.
#pragma once

#include <cstdint>
#include <string>
#include <vector>


namespace perch {

// One envelope check: the `quantile` of the contact `quantity` may get worse by at most
// `tolerance` (in the quantity's own unit, which its name carries: u_mps in m/s, pitch_rad in rad).
// Worse is the direction that moves the quantile toward or past its nearest bound of the success
// envelope (EnvelopeWorsening); an improvement never fails. With two_sided, any change beyond the
// tolerance fails, either way.
struct EnvelopeTolerance {
  std::string quantity;      // one of GateEnvelopeQuantities() ("u_mps", ...)
  std::string quantile;      // "q01" .. "q99"
  double probability = 0.5;  // quantile / 100
  double tolerance = 0.0;    // >= 0
  bool two_sided = false;    // `two_sided: true` in the quantity's map
};

// What "worse" is measured against: the success envelope (engine/success.h) and the perching
// height. Not keys of the `gate:` section: the study reader fills them from `success:` and
// `plan.target_z_m`; the defaults are those sections' defaults.
struct EnvelopeBounds {
  double min_normal_speed_mps = 0.3;  // U_min
  double max_normal_speed_mps = 1.2;  // U_max
  double target_z_m = 0.0;
};

// How much worse `now` is than `before` for `quantity` (> 0: worse, < 0: better), in its unit:
//   u_mps: the fall in distance to the nearer of U_min and U_max, min(U - U_min, U_max - U);
//   w_mps, q_radps: |now| - |before| (away from 0); pitch_rad: the same for theta - pi/2;
//   z_m: the same for z - target_z_m; time_s: now - before (later).
double EnvelopeWorsening(const EnvelopeBounds& bounds, const std::string& quantity, double before, double now);
// The direction in words, for the gate's table: "toward the nearer of U_min 0.3, U_max 1.2".
std::string EnvelopeWorseDirection(const EnvelopeBounds& bounds, const std::string& quantity);

struct GateSpec {
  // One-sided level of the success-rate tests: a drop is a regression when its p-value (McNemar,
  // paired) is below this, or when the (1 - significance) lower bound on the drop (two-proportion,
  // counts only) is above max_success_rate_drop.
  double significance = 0.01;
  // Practical margin: a drop in success rate must also be larger than this to count (0: any
  // significant drop fails).
  double max_success_rate_drop = 0.0;
  // Solver failures (too_many_steps, non_finite, solver_failure runs) may rise by at most this many.
  std::int64_t max_solver_failure_increase = 0;
  std::vector<EnvelopeTolerance> envelope;  // in file order
  EnvelopeBounds bounds;                    // from the study's success: and plan: sections
  // A/B gating in one run: `candidate` is judged against `reference` on the same samples. Both
  // empty (no A/B) or both names of the study's controllers.
  std::string reference;
  std::string candidate;

  bool has_ab() const { return !candidate.empty(); }
};

// The contact quantities an envelope check may name: the names of ContactQuantity
// (engine/contact_quantities.h), in its order.
const std::vector<std::string>& GateEnvelopeQuantities();

// "q95" -> 0.95; false unless `key` is q01 .. q99 (two digits).
bool ParseQuantileKey(const std::string& key, double* probability);

}  // namespace perch
