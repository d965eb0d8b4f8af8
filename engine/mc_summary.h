// Robustness statistics of a Monte Carlo batch, accumulated block by block in sample order:
// per variant the success rate with Wilson and Clopper-Pearson intervals, failures per criterion
// and per outcome, the contact-state envelope with order-statistic quantile intervals, and the
// failing sample indices; between variants the paired table and McNemar's exact test.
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
#include "engine/study.h"
#include "engine/core/statistics.h"

namespace perch {

struct VariantTally {
  std::int64_t samples = 0;  // every sample, invalid ones included
  std::int64_t invalid = 0;  // outcome invalid_sample: not simulated, in no rate
  std::int64_t successes = 0;
  std::int64_t valid() const { return samples - invalid; }  // the denominator of every rate
  std::array<std::int64_t, kCriterionCount> criterion_failures{};  // among contacts
  std::map<std::string, std::int64_t> outcomes;                      // outcome name -> count
  std::array<std::vector<double>, kContactQuantityCount> contact_values;  // per ContactQuantity, contacts only
  std::array<std::vector<std::uint64_t>, kCriterionCount> failing_indices;
  std::vector<std::uint64_t> no_contact_indices;  // valid samples without contact
  std::vector<std::uint64_t> wall_clock_indices;  // stopped by simulation.max_wall_seconds
  std::int64_t steps = 0;
};

class McSummary {
 public:
  explicit McSummary(const Study& study);
  void Add(std::uint64_t first_index, std::span<const RunResult> results);  // a block, in order

  double SuccessHalfWidth(std::size_t variant) const;  // Wilson 95 % half-width over the valid samples
  const VariantTally& tally(std::size_t variant) const { return tallies_[variant]; }
  // Over the samples valid for both (the plant is the sample's, so that is every valid sample).
  PairedTable Paired(std::size_t a, std::size_t b) const;

  // The invalid samples (invalid for some variant: in practice for all, since the plant and the
  // wind are the sample's), in order, and how many violate each constraint (the text after
  // "Violated constraint: " of the outcome's message).
  const std::vector<std::uint64_t>& invalid_indices() const { return invalid_indices_; }
  const std::map<std::string, std::int64_t>& invalid_constraints() const { return invalid_constraints_; }

  const Study& study() const { return study_; }
  std::size_t variants() const { return tallies_.size(); }

 private:
  const Study& study_;
  std::vector<VariantTally> tallies_;
  // paired_[a][b] for a < b, updated per sample.
  std::vector<std::vector<PairedTable>> paired_;
  std::vector<std::uint64_t> invalid_indices_;
  std::map<std::string, std::int64_t> invalid_constraints_;
};

// The constraint an invalid_sample's message names: the text after "Violated constraint: ", or the
// whole message when it has none.
std::string ViolatedConstraintOf(const std::string& message);

}  // namespace perch
