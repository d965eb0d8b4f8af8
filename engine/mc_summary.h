// Robustness statistics of a Monte Carlo batch, accumulated block by block in sample order:
// per variant the success rate with Wilson and Clopper-Pearson intervals, failures per criterion
// and per outcome, and the contact-state envelope with order-statistic quantile intervals; between
// variants the paired table and McNemar's exact test. Its memory does not grow with the sample
// count: it keeps counts only. The envelope's exact order statistics come from a repeatable scan of
// the contact values (SetContactEnvelopes), which the caller keeps where it likes (perch mc: in the
// run folder's contacts.bin, reports/files/contact_spill.h), and so do the failing samples' indices.
// A sample whose dispersed plant or wind is not physical (outcome invalid_sample) is the sample's,
// not a controller's: it is counted apart, with the constraint it violates, and every rate, interval
// and paired count is over the valid samples only.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "engine/contact_quantities.h"
#include "engine/run.h"
#include "engine/study/study.h"
#include "engine/core/statistics.h"

namespace perch {

struct VariantTally {
  std::int64_t samples = 0;  // every sample, invalid ones included
  std::int64_t invalid = 0;  // outcome invalid_sample: not simulated, in no rate
  std::int64_t successes = 0;
  std::int64_t valid() const { return samples - invalid; }  // the denominator of every rate
  std::int64_t contacts = 0;    // valid samples with contact: the count of every envelope quantity
  std::int64_t no_contact = 0;  // valid samples without contact
  std::int64_t wall_clock = 0;  // stopped by simulation.max_wall_seconds
  std::array<std::int64_t, kCriterionCount> criterion_failures{};  // among contacts
  // Contacts that fail this criterion and no other: what fixing that one limit alone would recover.
  std::array<std::int64_t, kCriterionCount> sole_criterion_failures{};
  std::map<std::string, std::int64_t> outcomes;                      // outcome name -> count
  std::int64_t steps = 0;
};

// The probabilities of the contact envelope's quantiles (summary.json, the printed table).
inline constexpr double kEnvelopeProbabilities[] = {0.01, 0.05, 0.5, 0.95, 0.99};

// Per ContactQuantity, the envelope of one variant's contacts.
using ContactEnvelope = std::array<Envelope, kContactQuantityCount>;

// The stream of variant k's quantity q in the scan SetContactEnvelopes reads.
constexpr std::size_t ContactStream(std::size_t variant, std::size_t quantity) {
  return variant * kContactQuantityCount + quantity;
}

class McSummary {
 public:
  explicit McSummary(const Study& study);
  void Add(std::span<const RunResult> results);  // a block of samples (counts only: the order does not matter)

  double SuccessHalfWidth(std::size_t variant) const;  // Wilson 95 % half-width over the valid samples
  const VariantTally& tally(std::size_t variant) const { return tallies_[variant]; }
  // Over the samples valid for both (the plant is the sample's, so that is every valid sample).
  PairedTable Paired(std::size_t a, std::size_t b) const;

  // The number of invalid samples (invalid for some variant: in practice for all, since the plant
  // and the wind are the sample's) and how many violate each constraint (the text after
  // "Violated constraint: " of the outcome's message).
  std::int64_t invalid_samples() const { return invalid_samples_; }
  const std::map<std::string, std::int64_t>& invalid_constraints() const { return invalid_constraints_; }

  // The contact envelopes, exact, from `scan`: every contact value of the samples added, stream
  // ContactStream(k, q) for variant k and quantity q (SummarizeEnvelopes, engine/core/statistics.h).
  // The scan's Status when it fails; kFailure when its counts are not the tallies' contacts.
  Status SetContactEnvelopes(const RepeatableScan& scan);
  // Variant k's envelopes; SetContactEnvelopes must have run (always checked).
  const ContactEnvelope& envelope(std::size_t variant) const;

  const Study& study() const { return study_; }
  std::size_t variants() const { return tallies_.size(); }

 private:
  const Study& study_;
  std::vector<VariantTally> tallies_;
  // paired_[a][b] for a < b, updated per sample.
  std::vector<std::vector<PairedTable>> paired_;
  std::int64_t invalid_samples_ = 0;
  std::map<std::string, std::int64_t> invalid_constraints_;
  std::vector<ContactEnvelope> envelopes_;  // empty until SetContactEnvelopes
};

// The constraint an invalid_sample's message names: the text after "Violated constraint: ", or the
// whole message when it has none.
std::string ViolatedConstraintOf(const std::string& message);

}  // namespace perch
