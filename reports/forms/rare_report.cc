#include "reports/forms/rare_report.h"

#include "reports/files/json_fields.h"

#include "reports/files/output_files.h"
#include "reports/files/records_checkpoint.h"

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
  const JsonFields f(kRareFileName);
  try {
    if (!json.is_object() || !json.contains("schema_version") || json["schema_version"] != kRareSchemaVersion) {
      f.Fail("not a perch rare.json of schema " + std::to_string(kRareSchemaVersion));
    }
    RareProposal read;
    read.controller = f.String(json, "controller", "");
    const nlohmann::json& p = f.Object(json, "proposal", "");
    read.samples = f.Unsigned(p, "samples", "proposal.");
    read.nominal_fraction = f.Number(p, "nominal_fraction", "proposal.");
    const nlohmann::json& points = f.Array(p, "design_points", "proposal.");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string path = "proposal.design_points[" + std::to_string(i) + "].";
      std::vector<double> shift;
      for (const nlohmann::json& v : f.Array(points[i], "shift", path)) shift.push_back(f.NumberValue(v, path + "shift[]"));
      read.shifts.push_back(shift);
    }
    *proposal = std::move(read);
    return true;
  } catch (const JsonFieldError& e) {
    *error = e.what();
    return false;
  }
}

Status WriteRareFolder(OutputFolder& folder, const Study& study, const nlohmann::json& rare,
                       const std::string& records, const TableSchema& records_schema) {
  std::string error;
  if (!folder.WriteFile("study.resolved.yaml", study.resolved_yaml, &error) ||
      !folder.WriteTable(kRecordsFileName, records, records_schema, &error) ||
      !folder.WriteFile(kRareFileName, rare.dump(2) + "\n", &error)) {
    return Status::Failure(error);
  }
  return Status::Ok();
}

}  // namespace perch
