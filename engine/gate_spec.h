// The `gate:` section of a study: how `perch gate` judges a controller change (the significance of
// the success-rate tests, a practical margin, the contact-envelope quantiles and their tolerances,
// the allowed rise in solver failures, and an optional reference/candidate pair for A/B gating in
// one run). Only the judging lives here; reports/gate.h does the comparison and
// engine/study_reader.cc reads the section.
#pragma once

#include <cstdint>
#include <string>
#include <vector>


namespace perch {

// One envelope check: the `quantile` of the contact `quantity` may move by at most `tolerance`
// (in the quantity's own unit, which its name carries: u_mps in m/s, pitch_rad in rad) either way.
struct EnvelopeTolerance {
  std::string quantity;      // one of GateEnvelopeQuantities() ("u_mps", ...)
  std::string quantile;      // "q01" .. "q99"
  double probability = 0.5;  // quantile / 100
  double tolerance = 0.0;    // >= 0
};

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
