// summary.json and the printed summary: the JSON and text forms of engine's McSummary, with the
// run's provenance (config hash, engine version, seed, sampler, completeness).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// The line beside every ranking of a Monte Carlo batch (the printed summary, index.html): perch mc
// runs the gains the study names and tunes nothing, so a low rate may be the gains, not the law.
// Nothing in a study says whether its gains were tuned, so the note says whose gains they are.
inline constexpr const char* kGainsNote =
    "ranking at the gains the study names (perch mc tunes none); the tuned comparison: "
    "configs/paper_mc_tuned.yaml, docs/tuning.md";

// The verdict's inputs, from an McSummary (SummaryText) or from summary.json (the report).
struct RankedVariant {
  std::string name;
  std::int64_t successes = 0;
  std::int64_t valid = 0;
};
struct PairedVerdict {
  std::string a, b;
  double p_two_sided = 1.0;
  double log10_p_two_sided = 0.0;
};

// The one sentence a summary opens with: the controller with the highest success rate and its 95 %
// Wilson interval, and which pairs the paired exact McNemar test tells apart (two-sided, at 0.05,
// Bonferroni over the pairs): "most robust here: Mod, 0.9354 [0.9304, 0.9401] (Wilson 95 %); every
// pair differs (...)", or the pairs not told apart (the first three, then how many more). A tie in rate
// goes to the first in the study's order.
std::string VerdictText(const std::vector<RankedVariant>& variants, const std::vector<PairedVerdict>& pairs);

// Both need the summary's contact envelopes (McSummary::SetContactEnvelopes).
nlohmann::json SummaryJson(const McSummary& summary, const SummaryProvenance& provenance);
std::string SummaryText(const McSummary& summary);

}  // namespace perch
