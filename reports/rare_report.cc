#include "reports/rare_report.h"

#include "reports/records_checkpoint.h"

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

bool ReadRareProposal(const nlohmann::json& json, RareProposal* proposal, std::string* error) {
  const auto bad = [&](const std::string& what) {
    *error = std::string(kRareFileName) + ": " + what;
    return false;
  };
  if (!json.is_object() || json.value("schema_version", 0) != kRareSchemaVersion) {
    return bad("not a perch rare.json of schema " + std::to_string(kRareSchemaVersion));
  }
  if (!json.contains("controller") || !json["controller"].is_string()) return bad("controller: missing");
  if (!json.contains("proposal") || !json["proposal"].is_object()) return bad("proposal: missing");
  const nlohmann::json& p = json["proposal"];
  if (!p.contains("samples") || !p["samples"].is_number_unsigned()) return bad("proposal.samples: missing");
  if (!p.contains("nominal_fraction") || !p["nominal_fraction"].is_number()) {
    return bad("proposal.nominal_fraction: missing");
  }
  if (!p.contains("design_points") || !p["design_points"].is_array()) return bad("proposal.design_points: missing");
  proposal->controller = json["controller"].get<std::string>();
  proposal->samples = p["samples"].get<std::uint64_t>();
  proposal->nominal_fraction = p["nominal_fraction"].get<double>();
  proposal->shifts.clear();
  for (const nlohmann::json& point : p["design_points"]) {
    if (!point.contains("shift") || !point["shift"].is_array()) return bad("proposal.design_points[].shift: missing");
    std::vector<double> shift;
    for (const nlohmann::json& v : point["shift"]) {
      if (!v.is_number()) return bad("proposal.design_points[].shift: not a number");
      shift.push_back(v.get<double>());
    }
    proposal->shifts.push_back(shift);
  }
  return true;
}

Status WriteRareFolder(OutputFolder& folder, const Study& study, const nlohmann::json& rare,
                       const std::string& records) {
  std::string error;
  if (!folder.WriteFile("study.resolved.yaml", study.resolved_yaml, &error) ||
      !folder.WriteFile(kRecordsFileName, records, &error) ||
      !folder.WriteFile(kRareFileName, rare.dump(2) + "\n", &error)) {
    return Status::Failure(error);
  }
  return Status::Ok();
}

}  // namespace perch
