#include "engine/mc_summary.h"

namespace perch {

McSummary::McSummary(const Study& study) : study_(study), tallies_(study.controllers.size()) {
  paired_.assign(study.controllers.size(), std::vector<PairedTable>(study.controllers.size(), PairedTable{0, 0, 0, 0}));
}

std::string ViolatedConstraintOf(const std::string& message) {
  const std::string marker = "Violated constraint: ";
  const std::size_t at = message.find(marker);
  return at == std::string::npos ? message : message.substr(at + marker.size());
}

void McSummary::Add(std::uint64_t first_index, std::span<const RunResult> results) {
  const std::size_t variants = tallies_.size();
  const std::size_t samples = results.size() / variants;
  for (std::size_t j = 0; j < samples; ++j) {
    const std::uint64_t index = first_index + j;
    const RunResult* invalid = nullptr;
    for (std::size_t k = 0; k < variants; ++k) {
      const RunResult& r = results[j * variants + k];
      VariantTally& t = tallies_[k];
      ++t.samples;
      t.steps += r.outcome.steps;
      ++t.outcomes[ToString(r.outcome.kind)];
      if (r.outcome.kind == OutcomeKind::kInvalidSample) {
        ++t.invalid;
        invalid = &r;
        continue;
      }
      if (r.verdict.success) ++t.successes;
      if (r.outcome.kind == OutcomeKind::kWallClockLimit) t.wall_clock_indices.push_back(index);
      if (!r.verdict.contact) {
        t.no_contact_indices.push_back(index);
        continue;
      }
      for (std::size_t c = 0; c < kCriterionCount; ++c) {
        if (!(r.verdict.margins[c] >= 0.0)) {
          ++t.criterion_failures[c];
          t.failing_indices[c].push_back(index);
        }
      }
      const ContactValues values = ContactQuantities(r.outcome);
      for (std::size_t q = 0; q < kContactQuantityCount; ++q) t.contact_values[q].push_back(values[q]);
    }
    if (invalid != nullptr) {
      invalid_indices_.push_back(index);
      ++invalid_constraints_[ViolatedConstraintOf(invalid->outcome.message)];
      continue;  // in no paired count
    }
    for (std::size_t a = 0; a < variants; ++a) {
      for (std::size_t b = a + 1; b < variants; ++b) {
        const bool sa = results[j * variants + a].verdict.success;
        const bool sb = results[j * variants + b].verdict.success;
        PairedTable& p = paired_[a][b];
        if (sa && sb) ++p.both;
        else if (sa) ++p.only_a;
        else if (sb) ++p.only_b;
        else ++p.neither;
      }
    }
  }
}

double McSummary::SuccessHalfWidth(std::size_t variant) const {
  const VariantTally& t = tallies_[variant];
  const Interval w = WilsonInterval(t.successes, t.valid());
  return 0.5 * (w.upper - w.lower);
}

PairedTable McSummary::Paired(std::size_t a, std::size_t b) const { return paired_[a][b]; }

}  // namespace perch
