#include "reports/forms/summary_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/core/format.h"

namespace perch {
namespace {

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Per contact quantity: count, min, max and the quantiles with their 95 % intervals.
nlohmann::json EnvelopeJson(const ContactEnvelope& envelopes) {
  nlohmann::json envelope = nlohmann::json::object();
  for (std::size_t q = 0; q < kContactQuantityCount; ++q) {
    const Envelope& e = envelopes[q];
    nlohmann::json quantiles = nlohmann::json::array();
    for (const QuantileEstimate& qe : e.quantiles) {
      quantiles.push_back({{"p", qe.probability},
                           {"value", qe.value},
                           {"ci_95", {qe.lower, qe.upper}},
                           {"ci_exact", qe.interval_exact}});
    }
    envelope[ToString(ContactQuantity(q))] = {
        {"count", e.count}, {"min", NumberOrNull(e.min)}, {"max", NumberOrNull(e.max)}, {"quantiles", quantiles}};
  }
  return envelope;
}

// Over no valid sample there is no rate: null, never 0 (which reads as "every run failed").
nlohmann::json SuccessRateJson(const VariantTally& t) {
  if (t.valid() == 0) return nullptr;
  return static_cast<double>(t.successes) / static_cast<double>(t.valid());
}

std::string SuccessRateText(const VariantTally& t) {
  if (t.valid() == 0) return "no valid sample";
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", static_cast<double>(t.successes) / static_cast<double>(t.valid()));
  return text;
}

nlohmann::json VariantJson(const McSummary& summary, std::size_t k) {
  const Study& study = summary.study();
  const VariantTally& t = summary.tally(k);
  const Interval wilson = WilsonInterval(t.successes, t.valid());
  const Interval cp = ClopperPearsonInterval(t.successes, t.valid());
  nlohmann::json v;
  v["name"] = study.controllers[k].name;
  v["type"] = study.controllers[k].type;
  v["samples"] = t.samples;
  v["valid_samples"] = t.valid();
  v["invalid_samples"] = t.invalid;
  v["successes"] = t.successes;
  v["success_rate"] = SuccessRateJson(t);  // over the valid samples, as are both intervals
  v["wilson_95"] = {wilson.lower, wilson.upper};
  v["clopper_pearson_95"] = {cp.lower, cp.upper};
  v["outcomes"] = t.outcomes;
  nlohmann::json failures = nlohmann::json::object();
  for (std::size_t c = 0; c < kCriterionCount; ++c) failures[ToString(Criterion(c))] = t.criterion_failures[c];
  v["criterion_failures"] = failures;
  nlohmann::json sole = nlohmann::json::object();
  for (std::size_t c = 0; c < kCriterionCount; ++c) sole[ToString(Criterion(c))] = t.sole_criterion_failures[c];
  v["sole_criterion_failures"] = sole;
  v["no_contact"] = t.no_contact;
  v["contact_envelope"] = EnvelopeJson(summary.envelope(k));
  v["solver_steps"] = t.steps;
  const FlightComputer& fc = study.controllers[k].flight_computer;
  nlohmann::json noise = nlohmann::json::object();
  for (std::size_t i = 0; i < kSensorNoiseKeys.size(); ++i) noise[kSensorNoiseKeys[i]] = fc.noise_stddev[i];
  v["flight_computer"] = {{"rate_hz", fc.rate_hz}, {"pose_delay_s", fc.pose_delay_s}, {"noise_stddev", noise}};
  return v;
}

// What the plant and the air may do beyond the initial errors (the report's disturbance table).
nlohmann::json DisturbancesJson(const Study& study) {
  nlohmann::json disturbances = nlohmann::json::array();
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    if (!IsVehicleParameter(p.target) && !IsWindParameter(p.target)) continue;
    disturbances.push_back({{"target", ToString(p.target)}, {"distribution", p.distribution.ToString()}});
  }
  return disturbances;
}

// The sampled initial-state errors (the perturbation box of the report's first sentence).
nlohmann::json InitialErrorsJson(const Study& study) {
  nlohmann::json errors = nlohmann::json::array();
  for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
    if (IsVehicleParameter(p.target) || IsWindParameter(p.target)) continue;
    errors.push_back({{"target", ToString(p.target)}, {"distribution", p.distribution.ToString()}});
  }
  return errors;
}

// The success envelope every run is judged against (the report's second sentence).
nlohmann::json SuccessCriteriaJson(const Study& study) {
  const SuccessCriteria& c = study.success;
  return {{"min_normal_speed_mps", c.min_normal_speed_mps},   {"max_normal_speed_mps", c.max_normal_speed_mps},
          {"max_tangential_speed_mps", c.max_tangential_speed_mps}, {"pitch_tolerance_rad", c.pitch_tolerance_rad},
          {"max_pitch_rate_radps", c.max_pitch_rate_radps},   {"height_tolerance_m", c.height_tolerance_m},
          {"max_contact_time_s", c.max_contact_time_s}};
}

nlohmann::json PairedJson(const McSummary& summary) {
  const Study& study = summary.study();
  nlohmann::json pairs = nlohmann::json::array();
  for (std::size_t a = 0; a < summary.variants(); ++a) {
    for (std::size_t b = a + 1; b < summary.variants(); ++b) {
      const PairedTable p = summary.Paired(a, b);
      const McNemarResult m = McNemarExact(p.only_a, p.only_b);
      pairs.push_back({{"a", study.controllers[a].name},
                       {"b", study.controllers[b].name},
                       {"valid_samples", p.both + p.only_a + p.only_b + p.neither},
                       {"invalid_samples", summary.invalid_samples()},
                       {"both_succeed", p.both},
                       {"only_a", p.only_a},
                       {"only_b", p.only_b},
                       {"neither", p.neither},
                       {"mcnemar_p_two_sided", m.p_two_sided},
                       {"mcnemar_p_a_better", m.p_a_better},
                       {"mcnemar_p_b_better", m.p_b_better},
                       // Finite where the p-values underflow to 0 (engine/core/statistics.h).
                       {"mcnemar_log10_p_two_sided", m.log10_p_two_sided},
                       {"mcnemar_log10_p_a_better", m.log10_p_a_better},
                       {"mcnemar_log10_p_b_better", m.log10_p_b_better}});
    }
  }
  return pairs;
}

// The samples whose dispersed plant or wind is not physical: how many break which constraint (which
// samples: failures.csv, outcome invalid_sample).
nlohmann::json InvalidJson(const McSummary& summary) {
  return {{"meaning", "the sample's dispersed plant or wind is not physical (outcome invalid_sample): not simulated, "
                      "left out of every success rate, interval, paired count and quantile"},
          {"samples_in", std::string(kFailuresFileName) + " (outcome invalid_sample)"},
          {"by_constraint", summary.invalid_constraints()}};
}

// Where the runs that did not succeed are listed, one row each: summary.json holds counts only.
nlohmann::json FailuresJson(const McSummary& summary) {
  return {{"file", kFailuresFileName},
          {"rows", FailureCount(summary)},
          {"columns", {"sample", "controller", "outcome", "criteria"}},
          {"meaning", "one row per run (sample, controller) that did not succeed, in sample order; criteria: the "
                      "failing criteria among contacts joined by ';', no_contact, or invalid_sample"}};
}

// "invalid samples: 30 of 100 (...): mass_kg > 0 30", or nothing when every sample is valid.
std::string InvalidText(const McSummary& summary) {
  if (summary.invalid_samples() == 0) return "";
  std::string text = "invalid samples: " + std::to_string(summary.invalid_samples()) + " of " +
                     std::to_string(summary.tally(0).samples) +
                     " (dispersed plant or wind not physical: not simulated, in no rate below):";
  for (const auto& [constraint, count] : summary.invalid_constraints()) {
    text += " " + constraint + " " + std::to_string(count) + ";";
  }
  text.back() = '\n';
  return text;
}

constexpr std::size_t kVerdictPairsListed = 3;  // the pairs not told apart that the verdict names

// The verdict's inputs from the tallies and the paired tables.
std::string VerdictOf(const McSummary& summary) {
  const Study& study = summary.study();
  std::vector<RankedVariant> variants;
  std::vector<PairedVerdict> pairs;
  for (std::size_t a = 0; a < summary.variants(); ++a) {
    variants.push_back({study.controllers[a].name, summary.tally(a).successes, summary.tally(a).valid()});
    for (std::size_t b = a + 1; b < summary.variants(); ++b) {
      const PairedTable p = summary.Paired(a, b);
      const McNemarResult m = McNemarExact(p.only_a, p.only_b);
      pairs.push_back({study.controllers[a].name, study.controllers[b].name, m.p_two_sided, m.log10_p_two_sided});
    }
  }
  return VerdictText(variants, pairs);
}

}  // namespace

std::string VerdictText(const std::vector<RankedVariant>& variants, const std::vector<PairedVerdict>& pairs) {
  const RankedVariant* best = nullptr;
  for (const RankedVariant& v : variants) {
    // successes / valid above best's, compared without division; a variant with no valid sample has no rate.
    if (v.valid > 0 && (best == nullptr || v.successes * best->valid > best->successes * v.valid)) best = &v;
  }
  if (best == nullptr) return "no valid sample: no controller to rank";
  const Interval wilson = WilsonInterval(best->successes, best->valid);
  char head[256];
  std::snprintf(head, sizeof(head), "%s: %s, %.4f [%.4f, %.4f] (Wilson 95 %%)",
                variants.size() == 1 ? "one controller" : "most robust here", best->name.c_str(),
                static_cast<double>(best->successes) / static_cast<double>(best->valid), wilson.lower, wilson.upper);
  if (pairs.empty()) return head;
  const double level = 0.05 / static_cast<double>(pairs.size());
  std::string apart;
  std::size_t differ = 0, listed = 0;
  for (const PairedVerdict& p : pairs) {
    if (p.p_two_sided < level) {
      ++differ;
    } else if (++listed <= kVerdictPairsListed) {  // one sentence: the paired table has them all
      apart += (apart.empty() ? "" : ", ") + p.a + " vs " + p.b + " (" +
               PValueText(p.p_two_sided, p.log10_p_two_sided, "%.2g") + ")";
    }
  }
  const std::string test = pairs.size() == 1 ? "McNemar exact, two-sided p < 0.05"
                                             : "McNemar exact, two-sided p < 0.05 / " + std::to_string(pairs.size()) +
                                                   " pairs, Bonferroni";
  if (differ == pairs.size()) return std::string(head) + "; every pair differs (" + test + ")";
  if (listed > kVerdictPairsListed) apart += " and " + std::to_string(listed - kVerdictPairsListed) + " more";
  return std::string(head) + "; " + std::to_string(differ) + " of " + std::to_string(pairs.size()) +
         " pairs differ (" + test + "); not told apart: " + apart;
}

std::uint64_t FailureCount(const McSummary& summary) {
  std::uint64_t failed = 0;
  for (std::size_t k = 0; k < summary.variants(); ++k) {
    failed += static_cast<std::uint64_t>(summary.tally(k).samples - summary.tally(k).successes);
  }
  return failed;
}

nlohmann::json SummaryJson(const McSummary& summary, const SummaryProvenance& provenance) {
  const Study& study = summary.study();
  nlohmann::json doc;
  doc["schema_version"] = kSummarySchemaVersion;
  doc["study"] = study.name;
  doc["config_hash"] = provenance.config_hash;
  doc["engine_version"] = provenance.engine_version;
  doc["seed"] = provenance.seed;
  doc["sampler"] = provenance.sampler;
  doc["samples_requested"] = provenance.samples_requested;
  doc["samples"] = summary.variants() == 0 ? 0 : summary.tally(0).samples;
  doc["valid_samples"] = summary.variants() == 0 ? 0 : summary.tally(0).valid();
  doc["invalid_samples"] = summary.invalid_samples();
  doc["invalid"] = InvalidJson(summary);
  doc["failures"] = FailuresJson(summary);
  doc["complete"] = provenance.complete;
  nlohmann::json variants = nlohmann::json::array();
  for (std::size_t k = 0; k < summary.variants(); ++k) variants.push_back(VariantJson(summary, k));
  doc["variants"] = variants;
  doc["initial_errors"] = InitialErrorsJson(study);
  doc["disturbances"] = DisturbancesJson(study);
  doc["success_criteria"] = SuccessCriteriaJson(study);
  doc["paired"] = PairedJson(summary);
  // Only when it happened, so a summary without it stays what it always was.
  nlohmann::json wall = nlohmann::json::object();
  for (std::size_t k = 0; k < summary.variants(); ++k) {
    if (summary.tally(k).wall_clock > 0) wall[study.controllers[k].name] = summary.tally(k).wall_clock;
  }
  if (!wall.empty()) {
    doc["reproducible"] = false;
    doc["not_reproducible"] = {{"reason", "runs stopped by simulation.max_wall_seconds, a wall-clock limit: another "
                                          "machine or load may stop other runs"},
                               {"runs", wall},
                               {"samples_in", std::string(kFailuresFileName) + " (outcome wall_clock_limit)"}};
  }
  return doc;
}

std::string SummaryText(const McSummary& summary) {
  const Study& study = summary.study();
  std::ostringstream out;
  char line[512];
  // The answer first: the verdict and whose gains it is about, then the detail.
  if (summary.variants() > 0) out << VerdictOf(summary) << "\n" << kGainsNote << "\n" << InvalidText(summary);
  for (std::size_t k = 0; k < summary.variants(); ++k) {
    const VariantTally& t = summary.tally(k);
    const Interval wilson = WilsonInterval(t.successes, t.valid());
    const Interval cp = ClopperPearsonInterval(t.successes, t.valid());
    std::snprintf(line, sizeof(line),
                  "%s (%s): success %lld/%lld valid = %s (%lld invalid)  Wilson 95%% [%.4f, %.4f]  "
                  "Clopper-Pearson 95%% [%.4f, %.4f]\n",
                  study.controllers[k].name.c_str(), study.controllers[k].type.c_str(),
                  static_cast<long long>(t.successes), static_cast<long long>(t.valid()), SuccessRateText(t).c_str(),
                  static_cast<long long>(t.invalid), wilson.lower, wilson.upper, cp.lower, cp.upper);
    out << line;
    out << "  outcomes:";
    for (const auto& [name, count] : t.outcomes) out << " " << name << " " << count;
    out << "\n  failures by criterion (among contacts):";
    for (std::size_t c = 0; c < kCriterionCount; ++c) {
      out << " " << ToString(Criterion(c)) << " " << t.criterion_failures[c];
    }
    out << "\n  failing that criterion alone:";
    for (std::size_t c = 0; c < kCriterionCount; ++c) {
      out << " " << ToString(Criterion(c)) << " " << t.sole_criterion_failures[c];
    }
    out << "\n";
    std::snprintf(line, sizeof(line), "  %-10s %10s %10s %10s %10s %10s %10s %10s\n", "contact", "min", "q01", "q05",
                  "median", "q95", "q99", "max");
    out << line;
    for (std::size_t q = 0; q < kContactQuantityCount; ++q) {
      const Envelope& e = summary.envelope(k)[q];
      if (e.count == 0) continue;
      std::snprintf(line, sizeof(line), "  %-10s %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f\n",
                    ToString(ContactQuantity(q)).c_str(), e.min, e.quantiles[0].value, e.quantiles[1].value,
                    e.quantiles[2].value, e.quantiles[3].value, e.quantiles[4].value, e.max);
      out << line;
    }
  }
  for (std::size_t a = 0; a < summary.variants(); ++a) {
    for (std::size_t b = a + 1; b < summary.variants(); ++b) {
      const PairedTable p = summary.Paired(a, b);
      const McNemarResult m = McNemarExact(p.only_a, p.only_b);
      std::snprintf(line, sizeof(line),
                    "paired %s vs %s: both %lld, only %s %lld, only %s %lld, neither %lld (%zu invalid); McNemar "
                    "exact %s (two-sided)\n",
                    study.controllers[a].name.c_str(), study.controllers[b].name.c_str(),
                    static_cast<long long>(p.both), study.controllers[a].name.c_str(),
                    static_cast<long long>(p.only_a), study.controllers[b].name.c_str(),
                    static_cast<long long>(p.only_b), static_cast<long long>(p.neither),
                    static_cast<std::size_t>(summary.invalid_samples()), PValueText(m.p_two_sided, m.log10_p_two_sided).c_str());
      out << line;
    }
  }
  return out.str();
}

}  // namespace perch
