#include "sweeps/ablation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "controllers/mixer.h"
#include "controllers/tracking.h"
#include "engine/core/format.h"
#include "engine/core/statistics.h"
#include "engine/monte_carlo.h"
#include "engine/simulator.h"
#include "engine/study/derived_study.h"

namespace perch {
namespace {

struct FactorDefinition {
  const char* key;
  const char* code;
  std::vector<std::string> levels;
};

// The modelling choices the ablation knows, with their values from the enums' name tables, so a
// new mixer or attitude command joins the ablation by being named there.
const std::vector<FactorDefinition>& FactorDefinitions() {
  static const std::vector<FactorDefinition> factors = {
      {"mixer", "mix", EnumNames<MixerKind>()},
      {"pitch_command", "pc", EnumNames<PitchCommandSource>()},
      {"lag_compensation", "lag", {"true", "false"}},
      {"acceleration_feedforward", "aff", {"true", "false"}},
      {"pitch_accel_feedforward", "qff", {"true", "false"}},
      {"initial_rotors", "rot", EnumNames<InitialRotors>()},
  };
  return factors;
}

std::string ShortValue(const std::string& value) {
  if (value == "true") return "on";
  if (value == "false") return "off";
  return value;
}

// "Mod~mix=moment_first~lag=off"; the configured variant keeps the plain name. A name past the
// loader's 100 bytes becomes "Mod~v<index>" (ablation.json lists every variant's values).
std::string VariantName(const std::string& base, const std::vector<AblationFactor>& factors,
                        const std::vector<std::string>& values, std::size_t index) {
  std::string name = base;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (values[f] != factors[f].configured) name += "~" + factors[f].code + "=" + ShortValue(values[f]);
  }
  return name.size() <= 100 ? name : base + "~v" + std::to_string(index);
}

void AddVariant(const std::string& base, const std::vector<AblationFactor>& factors, std::vector<std::string> values,
                std::vector<AblationVariant>* variants) {
  AblationVariant v;
  v.name = VariantName(base, factors, values, variants->size());
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (values[f] != factors[f].configured) v.changed.push_back(factors[f].key);
  }
  v.values = std::move(values);
  variants->push_back(std::move(v));
}

// Every combination in mixed-radix order (the first factor slowest), the configured one left out.
void AddFactorial(const std::string& base, const std::vector<AblationFactor>& factors,
                  std::vector<AblationVariant>* variants) {
  std::vector<std::size_t> digit(factors.size(), 0);
  while (true) {
    std::vector<std::string> values;
    for (std::size_t f = 0; f < factors.size(); ++f) values.push_back(factors[f].levels[digit[f]]);
    bool configured = true;
    for (std::size_t f = 0; f < factors.size(); ++f) configured = configured && values[f] == factors[f].configured;
    if (!configured) AddVariant(base, factors, values, variants);
    std::size_t f = factors.size();
    while (f > 0 && ++digit[f - 1] == factors[f - 1].levels.size()) digit[--f] = 0;
    if (f == 0) return;
  }
}

}  // namespace

std::vector<std::string> AblationFactorKeys() {
  std::vector<std::string> keys;
  for (const FactorDefinition& d : FactorDefinitions()) keys.push_back(d.key);
  return keys;
}

Status MakeAblationPlan(const Study& study, const std::string& controller, bool factorial, AblationPlan* plan) {
  std::size_t k = 0;
  if (Status s = study.ControllerIndex("--controller", controller, &k); !s.ok()) return s;
  *plan = AblationPlan{};
  plan->controller = controller;
  plan->factorial = factorial;
  const auto& resolved = study.controllers[static_cast<std::size_t>(k)].resolved_options;
  for (const FactorDefinition& d : FactorDefinitions()) {
    AblationFactor f{d.key, d.code, d.levels, ""};
    for (const auto& [key, value] : resolved) {
      if (key == d.key) f.configured = value;
    }
    // The initial rotor speeds are the study's (simulation.initial_rotors) unless the entry has its own.
    if (f.key == "initial_rotors" && f.configured.empty()) f.configured = ToString(study.simulation.initial_rotors);
    if (f.configured.empty()) continue;  // the variant's type has no such option
    if (std::find(f.levels.begin(), f.levels.end(), f.configured) == f.levels.end()) {
      std::string known;
      for (const std::string& level : f.levels) known += (known.empty() ? "" : ", ") + level;
      return Status::BadInput(study.source + ": controller " + controller + " has " + f.key + " = " + f.configured +
                              ", which the ablation does not know (it knows " + known + ")");
    }
    plan->factors.push_back(std::move(f));
  }
  std::vector<std::string> configured;
  for (const AblationFactor& f : plan->factors) configured.push_back(f.configured);
  AddVariant(controller, plan->factors, configured, &plan->variants);
  if (factorial) {
    AddFactorial(controller, plan->factors, &plan->variants);
  } else {
    for (std::size_t f = 0; f < plan->factors.size(); ++f) {
      for (const std::string& level : plan->factors[f].levels) {
        if (level == plan->factors[f].configured) continue;
        std::vector<std::string> values = configured;
        values[f] = level;
        AddVariant(controller, plan->factors, values, &plan->variants);
      }
    }
  }
  StudyDerivation derivation;
  derivation.drop_sections = {"sweep", "gate"};
  derivation.source_suffix = " (ablation of " + controller + ")";
  for (const AblationVariant& v : plan->variants) {
    StudyDerivation::ControllerCopy copy{controller, v.name, {}};
    for (std::size_t f = 0; f < plan->factors.size(); ++f) copy.options.emplace_back(plan->factors[f].key, v.values[f]);
    derivation.controller_copies.push_back(std::move(copy));
  }
  if (Status loaded = LoadDerivedStudy(study, derivation, &plan->study); !loaded.ok()) return loaded;
  return Status::Ok();
}

namespace {

class AblationSink : public BatchSink {
 public:
  explicit AblationSink(McSummary* summary) : summary_(summary) {}
  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation>, std::span<const RunResult> results) override {
    summary_->Add(results);
    return SinkVerdict::kContinue;  // the batch runner updates the progress
  }

 private:
  McSummary* summary_;
};

}  // namespace

Status RunAblation(const AblationPlan& plan, const AblationOptions& options, AblationResult* result) {
  const Study& study = plan.study;
  *result = AblationResult{};
  result->planned = study.has_monte_carlo_perturbations() ? static_cast<std::uint64_t>(study.monte_carlo.samples)
                                                          : study.cases.size();
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  if (Status s = MakeSampleSource(study, result->planned, &draw, &columns); !s.ok()) return s;
  McSummary summary(study);
  AblationSink sink(&summary);
  BatchOptions batch;
  batch.sample_count = result->planned;
  batch.control = options.control;
  ProgressReporter* progress = options.control.progress;
  if (progress != nullptr) progress->Start("perch ablate " + study.name + " " + plan.controller, result->planned);
  const BatchReport report = RunBatch(study, draw, batch, &sink);
  if (progress != nullptr) progress->Finish(report.samples_done);
  result->samples = report.samples_done;
  result->interrupted = report.interrupted;
  result->wall_seconds = report.wall_seconds;
  result->threads = report.threads;
  for (std::size_t k = 0; k < summary.variants(); ++k) {
    result->tallies.push_back(summary.tally(k));
    result->against_configured.push_back(k == 0 ? PairedTable{0, 0, 0, 0} : summary.Paired(0, k));
  }
  return Status::Ok();
}

namespace {

double Rate(const VariantTally& t) {
  return t.valid() > 0 ? static_cast<double>(t.successes) / static_cast<double>(t.valid()) : 0.0;
}

// Failures per criterion among contacts, and the runs without contact, by name.
std::vector<std::pair<std::string, std::int64_t>> FailureCounts(const VariantTally& t) {
  std::vector<std::pair<std::string, std::int64_t>> counts;
  for (std::size_t c = 0; c < kCriterionCount; ++c) counts.emplace_back(ToString(Criterion(c)), t.criterion_failures[c]);
  counts.emplace_back("no_contact", t.no_contact);
  return counts;
}

// The criterion (or no_contact) whose failure count differs most from the configured variant's;
// the first in table order on a tie; "none" when no count changes.
nlohmann::json MostChanged(const VariantTally& variant, const VariantTally& configured) {
  const auto mine = FailureCounts(variant), theirs = FailureCounts(configured);
  std::size_t best = 0;
  std::int64_t change = 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const std::int64_t d = mine[i].second - theirs[i].second;
    if (std::llabs(d) > std::llabs(change)) {
      change = d;
      best = i;
    }
  }
  if (change == 0) return {{"criterion", "none"}, {"failures", 0}, {"configured_failures", 0}, {"change", 0}};
  return {{"criterion", mine[best].first}, {"failures", mine[best].second},
          {"configured_failures", theirs[best].second}, {"change", change}};
}

// Per factor and value: the mean rate of the variants at that value minus the mean of those at the
// configured value (a full factorial's main effect; every value is averaged over the same
// combinations of the other factors).
nlohmann::json MainEffects(const AblationPlan& plan, const AblationResult& result) {
  nlohmann::json effects = nlohmann::json::array();
  for (std::size_t f = 0; f < plan.factors.size(); ++f) {
    const AblationFactor& factor = plan.factors[f];
    auto mean_at = [&](const std::string& level) {
      double sum = 0.0;
      int n = 0;
      for (std::size_t v = 0; v < plan.variants.size(); ++v) {
        if (plan.variants[v].values[f] != level) continue;
        sum += Rate(result.tallies[v]);
        ++n;
      }
      return n > 0 ? sum / n : 0.0;
    };
    const double base = mean_at(factor.configured);
    for (const std::string& level : factor.levels) {
      if (level == factor.configured) continue;
      effects.push_back({{"factor", factor.key}, {"from", factor.configured}, {"to", level},
                         {"mean_rate_change", mean_at(level) - base}});
    }
  }
  return effects;
}

}  // namespace

nlohmann::json AblationJson(const AblationPlan& plan, const AblationResult& result) {
  const Study& study = plan.study;
  nlohmann::json j;
  j["schema_version"] = 1;
  j["study"] = study.name;
  j["controller"] = plan.controller;
  j["type"] = study.controllers.empty() ? "" : study.controllers[0].type;
  j["mode"] = plan.factorial ? "factorial" : "one_at_a_time";
  j["complete"] = !result.interrupted;
  j["samples"] = result.samples;
  j["planned_samples"] = result.planned;
  j["sampler"] = study.has_monte_carlo_perturbations() ? ToString(study.monte_carlo.sampler) : "cases";
  j["seed"] = study.monte_carlo.seed;
  nlohmann::json factors = nlohmann::json::array();
  for (const AblationFactor& f : plan.factors) {
    factors.push_back({{"key", f.key}, {"code", f.code}, {"levels", f.levels}, {"configured", f.configured}});
  }
  j["factors"] = factors;
  nlohmann::json variants = nlohmann::json::array();
  const VariantTally& configured = result.tallies.at(0);
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const AblationVariant& variant = plan.variants[v];
    const VariantTally& t = result.tallies.at(v);
    const Interval wilson = WilsonInterval(t.successes, t.valid());
    nlohmann::json options = nlohmann::json::object();
    for (std::size_t f = 0; f < plan.factors.size(); ++f) options[plan.factors[f].key] = variant.values[f];
    nlohmann::json failures = nlohmann::json::object();
    for (const auto& [name, count] : FailureCounts(t)) failures[name] = count;
    nlohmann::json entry = {{"name", variant.name},
                            {"changed", variant.changed},
                            {"options", options},
                            {"successes", t.successes},
                            {"valid_samples", t.valid()},
                            {"invalid_samples", t.invalid},
                            {"success_rate", Rate(t)},
                            {"wilson_95", {wilson.lower, wilson.upper}},
                            {"rate_change", Rate(t) - Rate(configured)},
                            {"failures", failures}};
    if (v > 0) {
      const PairedTable& p = result.against_configured[v];
      const McNemarResult m = McNemarExact(p.only_b, p.only_a);  // A: the variant, B: the configured one
      entry["mcnemar"] = {{"only_variant", p.only_b},      {"only_configured", p.only_a},
                          {"p_two_sided", m.p_two_sided},  {"log10_p_two_sided", m.log10_p_two_sided},
                          {"p_variant_better", m.p_a_better}, {"p_variant_worse", m.p_b_better}};
      entry["most_changed"] = MostChanged(t, configured);
    }
    variants.push_back(entry);
  }
  j["variants"] = variants;
  if (plan.factorial) j["main_effects"] = MainEffects(plan, result);
  return j;
}

// A p-value for the table: 3 digits, or 10^(log10 p) where it underflowed.
std::string ShortPValue(const nlohmann::json& m) {
  char text[48];
  const double p = m["p_two_sided"].get<double>();
  if (p >= 1e-300) {
    std::snprintf(text, sizeof text, "%.3g", p);
  } else {
    std::snprintf(text, sizeof text, "10^%.1f", m["log10_p_two_sided"].get<double>());
  }
  return text;
}

std::string AblationSummaryText(const nlohmann::json& a) {
  std::ostringstream out;
  out << "ablation of " << a.value("controller", "") << " on " << a.value("study", "") << " ("
      << a.value("mode", "") << ", " << a.value("samples", 0) << " samples, the same for every variant)"
      << (a.value("complete", true) ? "" : " -- INCOMPLETE (interrupted)") << "\n";
  int width = 7;
  for (const auto& v : a["variants"]) width = std::max(width, static_cast<int>(v["name"].get<std::string>().size()));
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s %7s %18s %8s %12s  %s\n", width, "variant", "rate", "Wilson 95 %", "change",
                "McNemar p", "criterion changing most (failures)");
  out << line;
  for (const auto& v : a["variants"]) {
    std::string p = "(configured)", criterion;
    if (v.contains("mcnemar")) {
      p = ShortPValue(v["mcnemar"]);
      const auto& c = v["most_changed"];
      criterion = c["criterion"].get<std::string>();
      if (criterion != "none") {
        criterion += " " + std::to_string(c["configured_failures"].get<long long>()) + " -> " +
                     std::to_string(c["failures"].get<long long>());
      }
    }
    char interval[64];
    std::snprintf(interval, sizeof interval, "[%.4f, %.4f]", v["wilson_95"][0].get<double>(),
                  v["wilson_95"][1].get<double>());
    std::snprintf(line, sizeof line, "  %-*s %7.4f %18s %+8.4f %12s  %s\n", width, v["name"].get<std::string>().c_str(),
                  v["success_rate"].get<double>(), interval, v["rate_change"].get<double>(), p.c_str(),
                  criterion.c_str());
    out << line;
  }
  if (a.contains("main_effects")) {
    out << "  main effects (mean rate at the value minus at the configured value, over the other factors):\n";
    for (const auto& e : a["main_effects"]) {
      std::snprintf(line, sizeof line, "    %-26s %s -> %s: %+.4f\n", e["factor"].get<std::string>().c_str(),
                    e["from"].get<std::string>().c_str(), e["to"].get<std::string>().c_str(),
                    e["mean_rate_change"].get<double>());
      out << line;
    }
  }
  return out.str();
}

}  // namespace perch
