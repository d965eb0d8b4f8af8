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
// 3: no per-sample content (issue 15): the failing samples, the invalid ones and those stopped by the
// wall clock are rows of failures.csv ("failures"); per variant "no_contact", per controller the
// count of wall-clock runs ("not_reproducible"."runs").
inline constexpr int kSummarySchemaVersion = 3;

// The run folder's table of the runs that did not succeed, which summary.json points to; written by
// reports/files/contact_spill.h (WriteFailuresCsv). Named here, in the lower room, so that the
// summary's form needs nothing of the run format.
inline constexpr const char* kFailuresFileName = "failures.csv";

struct SummaryProvenance {
  std::string config_hash;
  std::string engine_version;
  std::uint64_t seed = 0;
  std::uint64_t samples_requested = 0;
  bool complete = true;
  std::string sampler;
};

// The runs (sample, controller) that did not succeed: the rows of failures.csv.
std::uint64_t FailureCount(const McSummary& summary);

// Both need the summary's contact envelopes (McSummary::SetContactEnvelopes).
nlohmann::json SummaryJson(const McSummary& summary, const SummaryProvenance& provenance);
std::string SummaryText(const McSummary& summary);

}  // namespace perch
