// shard.json: what one shard of `perch mc --shard K/N` is (its sample range, study, variants,
// record columns and provenance), written by the shard and read by `perch merge` from one key list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/perturbation.h"
#include "engine/core/status.h"
#include "reports/forms/summary_report.h"

namespace perch {

struct ShardInfo {
  struct Variant {
    std::string name;
    std::string type;
  };
  int shard = 0;   // K, 1-based
  int shards = 0;  // N
  std::uint64_t first_sample = 0;
  std::uint64_t end_sample = 0;
  bool complete = false;
  std::string study;
  std::vector<Variant> controllers;
  std::vector<PerturbationTarget> columns;
  SummaryProvenance provenance;  // complete is ShardInfo::complete
};

nlohmann::json ToJson(const ShardInfo& shard);
// Bad input ("not a perch shard description", an unknown column) when `json` is not one; the
// caller names the file.
Status FromJson(const nlohmann::json& json, ShardInfo* shard);

// The keys two shards of one run must agree on, with each one's value as JSON text (for messages).
std::vector<std::pair<std::string, std::string>> RunIdentityFields(const ShardInfo& shard);

}  // namespace perch
