// The folder of `perch rare --out DIR`: rare.json (the estimate, its zero-failure bound, and the
// proposal itself: design-point shifts, nominal share, seed and sample count, so that every
// importance draw can be rebuilt by its index), records.csv (one row per importance draw, as perch
// mc writes them) and study.resolved.yaml. Reading rare.json back is `perch replay DIR`'s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/rare_event.h"
#include "engine/study.h"
#include "reports/files/output_folder.h"

namespace perch {

inline constexpr int kRareSchemaVersion = 1;
inline constexpr const char* kRareFileName = "rare.json";

nlohmann::json RareJson(const Study& study, const RareOptions& options, const RareResult& result);

// What replay needs from rare.json: the controller and the proposal the draws came from.
struct RareProposal {
  std::string controller;
  std::uint64_t samples = 0;
  double nominal_fraction = 1.0;
  std::vector<std::vector<double>> shifts;  // one per design point, standard-normal units
};
// False with *error naming the key when `json` is not a rare.json of this schema.
bool ReadRareProposal(const nlohmann::json& json, RareProposal* proposal, std::string* error);

// Writes rare.json, records.csv (`records`: its whole text) with its sidecar records.schema.json and
// study.resolved.yaml into `folder`, opened (checked and locked) by the caller before the estimate ran.
Status WriteRareFolder(OutputFolder& folder, const Study& study, const nlohmann::json& rare,
                       const std::string& records, const TableSchema& records_schema);

}  // namespace perch
