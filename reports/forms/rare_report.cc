#include "reports/forms/rare_report.h"

namespace perch {
namespace {

nlohmann::json EstimateJson(const RareResult& r) {
  const WeightedEstimate& e = r.importance;
  return {{"probability", e.probability},
          {"standard_error", e.standard_error},
          {"lower", e.lower},
          {"upper", e.upper},
          {"interval", r.zero_failure_bound ? "zero-failure bound: Clopper-Pearson 95 % on the nominal-component draws"
                                            : "normal approximation 95 %"},
          {"samples", e.samples},
          {"failing", e.hits},
          {"effective_sample_size", e.effective_sample_size},
          {"nominal_component", {{"draws", r.nominal_draws}, {"failing", r.nominal_failures}}}};
}

}  // namespace

nlohmann::json RareJson(const Study& study, const RareOptions& options, const RareResult& result) {
  nlohmann::json j;
  j["schema_version"] = kRareSchemaVersion;
  j["study"] = study.name;
  j["controller"] = result.controller;
  j["criterion"] = options.criterion;
  nlohmann::json targets = nlohmann::json::array();
  for (PerturbationTarget t : result.targets) targets.push_back(ToString(t));
  j["targets"] = targets;
  nlohmann::json points = nlohmann::json::array();
  for (const RareResult::DesignPoint& p : result.design_points) {
    points.push_back({{"criterion", p.criterion}, {"beta", p.beta}, {"direction", p.direction}, {"shift", p.shift}});
  }
  j["proposal"] = {{"seed", study.monte_carlo.seed},
                   {"samples", options.samples},
                   {"nominal_fraction", result.nominal_fraction},
                   {"max_beta", options.max_beta},
                   {"design_points", points}};
  j["estimate"] = EstimateJson(result);
  if (result.has_plain) {
    j["plain_check"] = {{"samples", result.plain_samples},
                        {"failing", result.plain_failures},
                        {"clopper_pearson_lower", result.plain_lower},
                        {"clopper_pearson_upper", result.plain_upper}};
  }
  return j;
}

}  // namespace perch
