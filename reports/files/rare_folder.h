// The folder of `perch rare --out DIR`: rare.json (reports/forms/rare_report.h), records.csv (one
// row per importance draw, as perch mc writes them) with its sidecar, and study.resolved.yaml.
// Reading the proposal back from rare.json is `perch replay DIR`'s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/rare_event.h"
#include "engine/study/study.h"
#include "reports/files/output_folder.h"
#include "reports/forms/rare_report.h"
#include "reports/forms/table_schema.h"

namespace perch {

// What replay needs from rare.json: the controller and the proposal the draws came from.
struct RareProposal {
  std::string controller;
  std::uint64_t samples = 0;
  double nominal_fraction = 1.0;
  std::vector<std::vector<double>> shifts;  // one per design point, standard-normal units
};
// Bad input naming the key ("rare.json: ...") when `json` is not a rare.json of this schema.
Status ReadRareProposal(const nlohmann::json& json, RareProposal* proposal);

// Writes rare.json, records.csv (`records`: its whole text) with its sidecar records.schema.json,
// study.resolved.yaml and identity.json (reports/files/folder_identity.h: rare.json is one of its
// defining files) into `folder`, opened (checked and locked) by the caller before the estimate ran.
Status WriteRareFolder(OutputFolder& folder, const Study& study, const nlohmann::json& rare,
                       const std::string& records, const TableSchema& records_schema);

}  // namespace perch
