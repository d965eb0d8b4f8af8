// The gate's judgement, pure: a current GateRecord against a baseline's (or a candidate variant
// against a reference variant of the same run) under a study's GateSpec, as a table of checks —
// success rate (one-sided McNemar on the paired per-sample outcomes, or the two-proportion bound
// when only counts are known, both over the valid samples), contact-envelope quantiles within their
// tolerances, solver failures not increased, invalid samples unchanged — each with the numbers
// that decided it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/study/gate_spec.h"
#include "reports/gate/baseline.h"

namespace perch {

// The quantiles every baseline stores for every contact quantity, so that a tolerance can be added
// to the gate section later without regenerating the baseline.
const std::vector<std::string>& DefaultBaselineQuantiles();  // q01 q05 q50 q95 q99

struct GateCheck {
  std::string variant;  // "GTC"; in A/B mode "GTC-retuned vs GTC"
  // Against a baseline: the variant's resolved options differ from the baseline's (the text table
  // shows "GTC (changed)"; the JSON keeps the name and says "changed": true).
  bool variant_changed = false;
  // A/B: the row compares the candidate (current_*) with the reference (baseline_*) on the same samples;
  // the text table heads those columns "reference" and "candidate".
  bool ab = false;
  std::string check;    // "success rate", "solver failures", "invalid samples", "u_mps q95"
  std::string baseline_text, current_text, change_text, allowed_text, evidence_text;
  double baseline_value = 0.0;  // rate, count or quantile value; NaN when there is none
  double current_value = 0.0;
  double p_value = -1.0;        // success rate: the one-sided p-value; -1 otherwise
  double log10_p_value = 0.0;   // paired success rate: its log10, finite where p_value underflows
  // Envelope rows: how much worse the quantile got (> 0 worse, in its unit; EnvelopeWorsening), and
  // whether the row judged any change (two_sided) or only a worsening. NaN without both quantiles.
  double worsening = 0.0;
  bool two_sided = false;
  double bound = -1.0;          // counts-only success rate: the lower confidence bound on the drop; -1 otherwise
  bool regressed = false;
  std::vector<std::uint64_t> newly_failing;  // paired success rate: the first samples that now fail
};

// A variant whose law comes from a plugin, in the baseline and now: the gate judges a changed
// plugin (that is its job) and says which builds it compared.
struct GatePluginPair {
  std::string variant;
  std::string type;
  std::string baseline_plugin, baseline_hash;  // empty: a shipped type in the baseline
  std::string current_plugin, current_hash;
};

struct GateReport {
  std::string title;  // what was compared with what
  std::vector<GateCheck> checks;
  std::vector<GatePluginPair> plugins;  // against a baseline, every variant of a plugin's type

  bool passed() const;
  std::string ToText() const;  // the table, then one line per regression and a verdict line
  nlohmann::json ToJson() const;
};

// Bad input ("FILE: ...") when the baseline cannot judge `current` under `spec`: a variant of the
// study is missing from the baseline (or the other way round), or an envelope tolerance names a
// quantile the baseline does not hold.
Status CheckComparable(const GateSpec& spec, const GateRecord& baseline, const GateRecord& current,
                       const std::string& baseline_file);

// Every variant of `current` against the baseline's variant of the same name. Call
// CheckSameSampleSet and CheckComparable first.
void CompareWithBaseline(const GateSpec& spec, const GateRecord& baseline, const GateRecord& current,
                         GateReport* report);

// A/B: `candidate` against `reference`, both run on the same samples (per-sample outcomes needed).
void CompareCandidate(const GateSpec& spec, const VariantRecord& reference, const VariantRecord& candidate,
                      GateReport* report);

}  // namespace perch
