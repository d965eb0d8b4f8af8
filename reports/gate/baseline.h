// The gate's data and its file form. A GateRecord is what `perch gate` compares: the identity of
// the sample set (what generates and judges the samples, not the controllers under test) and, per
// controller variant, the counts, the contact-envelope quantiles and the per-sample outcomes.
// `perch gate --update-baseline` writes one as a small, diff-friendly JSON file with a checksum;
// `perch gate --baseline` reads it back and refuses a corrupted file or one made for other samples.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

inline constexpr int kBaselineFormatVersion = 1;
inline constexpr const char* kBaselineFormatName = "perch-gate-baseline";

struct VariantRecord {
  std::string name;          // as the study names it ("GTC")
  std::string type;          // registry name ("gtc")
  std::string options_hash;  // of the variant's resolved controller entry; informational
  // A plugin's law: the plugin file's content hash (the law's code, which options_hash cannot see)
  // and its path; both empty for a shipped type.
  std::string plugin_hash;
  std::string plugin;
  std::int64_t samples = 0;
  std::int64_t successes = 0;
  std::int64_t contacts = 0;
  std::int64_t solver_failures = 0;  // runs ending too_many_steps, non_finite or solver_failure
  // Runs ending invalid_sample (the sample's plant or wind is not physical), from `outcomes`: the
  // success rate is over the valid samples.
  std::int64_t invalid_samples() const {
    const auto it = outcomes.find(ToString(OutcomeKind::kInvalidSample));
    return it == outcomes.end() ? 0 : it->second;
  }
  std::int64_t valid_samples() const { return samples - invalid_samples(); }
  std::map<std::string, std::int64_t> outcomes;  // outcome name -> runs
  std::vector<std::uint8_t> success;  // per sample, 0 or 1; empty in a counts-only baseline
  // envelope[quantity]["q95"]: the contact quantiles (Hyndman-Fan type 7) over the runs that made
  // contact; no entry for a quantity when there was no contact.
  std::map<std::string, std::map<std::string, double>> envelope;

  bool has_per_sample_outcomes() const { return !success.empty(); }
};

// What makes two runs comparable sample by sample.
struct SampleSetIdentity {
  // ConfigHash of the resolved study without `name`, `controllers` and `gate`: vehicle, plan,
  // simulation, success envelope, cases and monte_carlo (perturbations, sampler, seed, N).
  std::string study_hash;
  std::map<std::string, std::string> section_hashes;  // the same per top-level key, to say what differs
  // FNV-1a 64 over the bits of every sample's perturbation, in index order: catches a change in
  // how the engine draws samples (or a cases_file whose rows changed) that the text cannot show.
  std::string samples_hash;
  std::uint64_t seed = 0;
  std::int64_t samples = 0;
  std::string sampler;  // "pseudo_random", "sobol", "latin_hypercube", or "cases"
};

struct GateRecord {
  std::string study;           // the study's name; informational
  std::string engine_version;  // informational
  SampleSetIdentity identity;
  std::vector<VariantRecord> variants;

  const VariantRecord* Find(const std::string& name) const;
};

// The sample set of a study (its Monte Carlo design, or its cases). Bad input when the study
// defines no samples.
Status IdentifySampleSet(const Study& study, SampleSetIdentity* identity);

// ConfigHash of controller variant k's resolved entry (its options, defaults included).
std::string VariantOptionsHash(const Study& study, std::size_t k);

// The baseline file text (JSON, keys sorted, one line per 256 samples of outcomes). Without
// per_sample_outcomes only the counts are kept and the gate falls back to the two-proportion bound.
std::string BaselineToJson(const GateRecord& record, bool per_sample_outcomes);

// Parses a baseline. Bad input ("FILE: ...") when the text is not JSON, the checksum does not
// match (corrupted or edited), the format is unknown, or a field is missing or inconsistent.
Status ParseBaseline(const std::string& text, const std::string& file, GateRecord* record);
// The same for a file; one that cannot be opened or read is bad input too (the baseline is the
// user's input, named by --baseline).
Status ReadBaselineFile(const std::string& path, GateRecord* record);

// Bad input saying what differs (seed, N, sampler, sections, or the drawn samples) when the
// baseline was made for another sample set than `current`.
Status CheckSameSampleSet(const GateRecord& baseline, const SampleSetIdentity& current,
                          const std::string& baseline_file, const std::string& study_file);

// Per-sample 0/1 outcomes as hex text: each digit holds 4 consecutive samples, the first one in
// the digit's highest bit ("8" = only the first succeeded), 64 digits (256 samples) per line, the
// last digit padded with zero bits.
std::vector<std::string> PackOutcomes(const std::vector<std::uint8_t>& outcomes);
// The inverse; false when the lines do not hold exactly `count` samples (with zero padding).
bool UnpackOutcomes(const std::vector<std::string>& lines, std::int64_t count, std::vector<std::uint8_t>* outcomes);

}  // namespace perch
