// summary.json and the printed summary: the JSON and text forms of engine's McSummary, with the
// run's provenance (config hash, engine version, seed, sampler, completeness).
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/mc_summary.h"

namespace perch {

// 2: success rates, intervals and paired counts over the valid samples; valid_samples,
// invalid_samples and `invalid` (issue 13).
inline constexpr int kSummarySchemaVersion = 2;

struct SummaryProvenance {
  std::string config_hash;
  std::string engine_version;
  std::uint64_t seed = 0;
  std::uint64_t samples_requested = 0;
  bool complete = true;
  std::string sampler;
};

nlohmann::json SummaryJson(const McSummary& summary, const SummaryProvenance& provenance);
std::string SummaryText(const McSummary& summary);

}  // namespace perch
