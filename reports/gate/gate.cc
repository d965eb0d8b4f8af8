#include "reports/gate/gate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "engine/core/format.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

constexpr std::size_t kNewlyFailingShown = 5;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Printf(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string Signed(double value, const char* format = "%+.4f") { return Printf(format, value + 0.0); }  // no "-0"

std::string Rate(std::int64_t successes, std::int64_t samples) {
  char text[96];
  if (samples == 0) return "no valid sample (0/0)";  // no rate: 0.0000 would read as every run failing
  std::snprintf(text, sizeof(text), "%.4f (%lld/%lld)", static_cast<double>(successes) / samples,
                static_cast<long long>(successes), static_cast<long long>(samples));
  return text;
}

std::string PValue(double p) { return Printf("%.3g", p); }

std::string VariantLabel(const GateCheck& c) { return c.variant + (c.variant_changed ? " (changed)" : ""); }

GateCheck SuccessRateCheck(const GateSpec& spec, const std::string& label, const VariantRecord& base,
                           const VariantRecord& cur, bool paired) {
  GateCheck c;
  c.variant = label;
  c.check = "success rate";
  // Over the valid samples (an invalid one is a failure bit in both arms: no paired information).
  const std::int64_t base_n = base.valid_samples(), cur_n = cur.valid_samples();
  // The decision takes no valid sample as a rate of 0, so a run that lost every sample cannot pass;
  // the values recorded (gate.json) are NaN, written null: there is no rate to show.
  const double base_rate = base_n > 0 ? static_cast<double>(base.successes) / base_n : 0.0;
  const double cur_rate = cur_n > 0 ? static_cast<double>(cur.successes) / cur_n : 0.0;
  c.baseline_value = base_n > 0 ? base_rate : kNaN;
  c.current_value = cur_n > 0 ? cur_rate : kNaN;
  c.baseline_text = Rate(base.successes, base_n);
  c.current_text = Rate(cur.successes, cur_n);
  const double drop = base_rate - cur_rate;
  c.change_text = Signed(-drop);
  const std::string margin = spec.max_success_rate_drop > 0.0 ? Printf("%.4f", spec.max_success_rate_drop) : "0";
  const double confidence = 1.0 - spec.significance;
  if (paired) {
    std::int64_t lost = 0, gained = 0;
    for (std::size_t i = 0; i < base.success.size(); ++i) {
      if (base.success[i] && !cur.success[i]) {
        ++lost;
        if (c.newly_failing.size() < kNewlyFailingShown) c.newly_failing.push_back(i);
      } else if (!base.success[i] && cur.success[i]) {
        ++gained;
      }
    }
    // One-sided, H1: the baseline succeeds more often. Only the discordant samples carry information.
    const McNemarResult m = McNemarExact(lost, gained);
    c.p_value = m.p_a_better;
    c.log10_p_value = m.log10_p_a_better;
    c.regressed = c.p_value < spec.significance && drop > spec.max_success_rate_drop;
    c.allowed_text = "p >= " + PValue(spec.significance) + (spec.max_success_rate_drop > 0.0 ? " or drop <= " + margin : "");
    c.evidence_text = "McNemar one-sided " + PValueText(c.p_value, c.log10_p_value, "%.3g") + " (lost " +
                      std::to_string(lost) + ", gained " + std::to_string(gained) + ")";
  } else {
    // Counts only: the (1 - significance) lower bound on the drop, from Newcombe's bound on the
    // opposite difference. It treats the arms as independent, which is conservative for runs on
    // the same samples (their outcomes are positively correlated).
    c.bound = -TwoProportionUpperBoundOnDrop(cur.successes, cur_n, base.successes, base_n, confidence);
    c.p_value = OneSidedPValueDrop(base.successes, base_n, cur.successes, cur_n);
    c.regressed = c.bound > spec.max_success_rate_drop;
    c.allowed_text = "lower bound on drop <= " + margin;
    c.evidence_text = "two-proportion " + Printf("%g", 100.0 * confidence) + "% lower bound on drop = " +
                      Printf("%.4f", c.bound) + " (z-test p = " + PValue(c.p_value) + ")";
  }
  return c;
}

GateCheck SolverFailureCheck(const GateSpec& spec, const std::string& label, const VariantRecord& base,
                             const VariantRecord& cur) {
  GateCheck c;
  c.variant = label;
  c.check = "solver failures";
  c.baseline_value = static_cast<double>(base.solver_failures);
  c.current_value = static_cast<double>(cur.solver_failures);
  c.baseline_text = std::to_string(base.solver_failures);
  c.current_text = std::to_string(cur.solver_failures);
  const std::int64_t increase = cur.solver_failures - base.solver_failures;
  c.change_text = (increase >= 0 ? "+" : "") + std::to_string(increase);
  c.allowed_text = "increase <= " + std::to_string(spec.max_solver_failure_increase);
  c.evidence_text = "runs ending too_many_steps, non_finite or solver_failure";
  c.regressed = increase > spec.max_solver_failure_increase;
  return c;
}

// Invalid samples are the sample set's (the dispersed plant is the sample's), so on the same samples
// their count is the same unless what perch accepts as a physical plant changed: any change moves
// every rate's denominator and fails, whichever way it goes. Kept apart from solver failures.
GateCheck InvalidSampleCheck(const std::string& label, const VariantRecord& base, const VariantRecord& cur) {
  GateCheck c;
  c.variant = label;
  c.check = "invalid samples";
  c.baseline_value = static_cast<double>(base.invalid_samples());
  c.current_value = static_cast<double>(cur.invalid_samples());
  c.baseline_text = std::to_string(base.invalid_samples());
  c.current_text = std::to_string(cur.invalid_samples());
  const std::int64_t change = cur.invalid_samples() - base.invalid_samples();
  c.change_text = (change >= 0 ? "+" : "") + std::to_string(change);
  c.allowed_text = "no change";
  c.evidence_text = "samples ending invalid_sample (plant or wind not physical), left out of the rate";
  c.regressed = change != 0;
  return c;
}

const double* Quantile(const VariantRecord& v, const std::string& quantity, const std::string& key) {
  const auto q = v.envelope.find(quantity);
  if (q == v.envelope.end()) return nullptr;
  const auto value = q->second.find(key);
  return value == q->second.end() ? nullptr : &value->second;
}

// Directional by default: only a move toward the quantity's nearest success bound counts against
// the tolerance (EnvelopeWorsening); two_sided: any move.
GateCheck EnvelopeCheck(const GateSpec& spec, const EnvelopeTolerance& t, const std::string& label,
                        const VariantRecord& base, const VariantRecord& cur) {
  GateCheck c;
  c.variant = label;
  c.check = t.quantity + " " + t.quantile;
  c.two_sided = t.two_sided;
  c.allowed_text = t.two_sided ? "|change| <= " + Printf("%g", t.tolerance)
                               : "worse by <= " + Printf("%g", t.tolerance) + " (worse: " +
                                     EnvelopeWorseDirection(spec.bounds, t.quantity) + ")";
  const double* b = Quantile(base, t.quantity, t.quantile);
  const double* now = Quantile(cur, t.quantity, t.quantile);
  c.baseline_value = b ? *b : kNaN;
  c.current_value = now ? *now : kNaN;
  c.baseline_text = b ? Printf("%.4f", *b) : "no contact";
  c.current_text = now ? Printf("%.4f", *now) : "no contact";
  c.evidence_text = "over " + std::to_string(base.contacts) + " -> " + std::to_string(cur.contacts) + " contacts";
  c.worsening = kNaN;
  if (b && now) {
    c.change_text = Signed(*now - *b);
    c.worsening = EnvelopeWorsening(spec.bounds, t.quantity, *b, *now);
    if (!t.two_sided) {
      c.evidence_text += c.worsening > 0.0 ? "; worse by " + Printf("%.4f", c.worsening)
                                           : "; not worse (" + Signed(c.worsening) + ")";
    }
    c.regressed = t.two_sided ? !(std::fabs(*now - *b) <= t.tolerance) : !(c.worsening <= t.tolerance);
  } else {
    c.change_text = "-";
    c.regressed = b != nullptr;  // contacts before, none now; none before is nothing to hold against
  }
  return c;
}

// `changed`: against a baseline, the variant's resolved options differ from the baseline's.
void CompareVariant(const GateSpec& spec, const std::string& label, const VariantRecord& base,
                    const VariantRecord& cur, bool paired, bool changed, GateReport* report) {
  const std::size_t first = report->checks.size();
  report->checks.push_back(SuccessRateCheck(spec, label, base, cur, paired));
  report->checks.push_back(SolverFailureCheck(spec, label, base, cur));
  report->checks.push_back(InvalidSampleCheck(label, base, cur));
  for (const EnvelopeTolerance& t : spec.envelope) report->checks.push_back(EnvelopeCheck(spec, t, label, base, cur));
  for (std::size_t i = first; i < report->checks.size(); ++i) report->checks[i].variant_changed = changed;
}

}  // namespace

const std::vector<std::string>& DefaultBaselineQuantiles() {
  static const std::vector<std::string> keys = {"q01", "q05", "q50", "q95", "q99"};
  return keys;
}

bool GateReport::passed() const {
  return std::none_of(checks.begin(), checks.end(), [](const GateCheck& c) { return c.regressed; });
}

namespace {

// The checks against the baseline (ab false) or of the A/B comparison (ab true) as one aligned table;
// nothing when there are none.
void PrintCheckTable(const std::vector<GateCheck>& checks, bool ab, std::ostringstream& out) {
  const std::vector<std::string> header = {"variant",  "check",   ab ? "reference" : "baseline",
                                           ab ? "candidate" : "current", "change", "allowed",
                                           "evidence", "verdict"};
  std::vector<std::vector<std::string>> rows;
  for (const GateCheck& c : checks) {
    if (c.ab != ab) continue;
    rows.push_back({VariantLabel(c), c.check, c.baseline_text, c.current_text, c.change_text, c.allowed_text,
                    c.evidence_text, c.regressed ? "REGRESSED" : "ok"});
  }
  if (rows.empty()) return;
  std::vector<std::size_t> width(header.size());
  for (std::size_t i = 0; i < header.size(); ++i) width[i] = header[i].size();
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  auto print = [&](const std::vector<std::string>& row) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(width[i] - row[i].size() + 2, ' ');
    }
    out << line << "\n";
  };
  print(header);
  for (const auto& row : rows) print(row);
}

}  // namespace

std::string GateReport::ToText() const {
  std::ostringstream out;
  if (!title.empty()) out << title << "\n";
  for (const GatePluginPair& p : plugins) {
    out << "  plugin law " << p.variant << " (" << p.type << "): baseline "
        << (p.baseline_hash.empty() ? std::string("a shipped type") : p.baseline_plugin + " hash " + p.baseline_hash)
        << ", now " << (p.current_hash.empty() ? std::string("a shipped type") : p.current_plugin + " hash " + p.current_hash)
        << (p.baseline_hash == p.current_hash ? " (the same build)" : " (another build)") << "\n";
  }
  PrintCheckTable(checks, false, out);
  PrintCheckTable(checks, true, out);
  std::size_t regressions = 0;
  for (const GateCheck& c : checks) {
    if (!c.regressed) continue;
    ++regressions;
    out << "REGRESSED: " << VariantLabel(c) << " " << c.check << ": " << c.baseline_text << " -> " << c.current_text
        << " (" << c.change_text << "; allowed " << c.allowed_text << "; " << c.evidence_text << ")";
    if (!c.newly_failing.empty()) {
      out << "; first samples that now fail:";
      for (std::uint64_t i : c.newly_failing) out << " " << i;
      out << " (perch replay STUDY --sample I --controller NAME shows one)";
    }
    out << "\n";
  }
  if (regressions == 0) {
    out << "gate: PASSED: all " << checks.size() << " checks within bounds\n";
  } else {
    out << "gate: FAILED: " << regressions << " of " << checks.size() << " checks regressed\n";
  }
  return out.str();
}

nlohmann::json GateReport::ToJson() const {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json doc;
  doc["title"] = title;
  doc["passed"] = passed();
  nlohmann::json list = nlohmann::json::array();
  for (const GateCheck& c : checks) {
    nlohmann::json j = {{"variant", c.variant},
                        {"changed", c.variant_changed},
                        {"check", c.check},
                        {"baseline", number(c.baseline_value)},
                        {"current", number(c.current_value)},
                        {"allowed", c.allowed_text},
                        {"evidence", c.evidence_text},
                        {"regressed", c.regressed}};
    if (c.p_value >= 0.0) j["p_value"] = c.p_value;
    if (c.p_value >= 0.0 && c.bound == -1.0) j["log10_p_value"] = c.log10_p_value;
    if (c.check != "success rate" && c.check != "solver failures") {
      j["two_sided"] = c.two_sided;
      j["worsening"] = number(c.worsening);
    }
    if (c.bound != -1.0) j["lower_bound_on_drop"] = c.bound;
    if (!c.newly_failing.empty()) j["first_newly_failing_samples"] = c.newly_failing;
    list.push_back(j);
  }
  doc["checks"] = list;
  if (!plugins.empty()) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const GatePluginPair& p : plugins) {
      pairs.push_back({{"variant", p.variant}, {"type", p.type},
                       {"baseline", {{"plugin", p.baseline_plugin}, {"hash", p.baseline_hash}}},
                       {"current", {{"plugin", p.current_plugin}, {"hash", p.current_hash}}}});
    }
    doc["plugins"] = pairs;
  }
  return doc;
}

Status CheckComparable(const GateSpec& spec, const GateRecord& baseline, const GateRecord& current,
                       const std::string& baseline_file) {
  std::string names;
  for (const VariantRecord& v : baseline.variants) names += (names.empty() ? "" : ", ") + v.name;
  for (const VariantRecord& v : current.variants) {
    if (baseline.Find(v.name) == nullptr) {
      return Status::BadInput(baseline_file + ": the baseline has no variant " + v.name + " (it holds " + names +
                              "). Rename the variant back, or regenerate the baseline with --update-baseline to gate a new one");
    }
  }
  for (const VariantRecord& v : baseline.variants) {
    if (current.Find(v.name) == nullptr) {
      return Status::BadInput(baseline_file + ": the baseline holds variant " + v.name +
                              ", which the study no longer has. Regenerate the baseline with --update-baseline if it "
                              "was removed on purpose");
    }
    for (const EnvelopeTolerance& t : spec.envelope) {
      // A variant without contacts has no quantiles at all; that is a result, not a format problem.
      if (v.contacts > 0 && Quantile(v, t.quantity, t.quantile) == nullptr) {
        return Status::BadInput(baseline_file + ": the baseline holds no " + t.quantity + " " + t.quantile +
                                " for variant " + v.name +
                                " (gate.envelope_tolerances asks for it). Regenerate the baseline with --update-baseline");
      }
    }
  }
  return Status::Ok();
}

void CompareWithBaseline(const GateSpec& spec, const GateRecord& baseline, const GateRecord& current,
                         GateReport* report) {
  for (const VariantRecord& cur : current.variants) {
    const VariantRecord& base = *baseline.Find(cur.name);
    const bool paired = base.has_per_sample_outcomes() && cur.has_per_sample_outcomes() &&
                        base.success.size() == cur.success.size();
    // A plugin's law changes with its code as well as with its options.
    const bool changed = base.options_hash != cur.options_hash || base.plugin_hash != cur.plugin_hash;
    CompareVariant(spec, cur.name, base, cur, paired, changed, report);
    if (!base.plugin_hash.empty() || !cur.plugin_hash.empty()) {
      report->plugins.push_back({cur.name, cur.type, base.plugin, base.plugin_hash, cur.plugin, cur.plugin_hash});
    }
  }
}

void CompareCandidate(const GateSpec& spec, const VariantRecord& reference, const VariantRecord& candidate,
                      GateReport* report) {
  const std::size_t first = report->checks.size();
  CompareVariant(spec, candidate.name + " vs " + reference.name, reference, candidate,
                 reference.has_per_sample_outcomes() && candidate.has_per_sample_outcomes(), false, report);
  for (std::size_t i = first; i < report->checks.size(); ++i) report->checks[i].ab = true;
}

}  // namespace perch
