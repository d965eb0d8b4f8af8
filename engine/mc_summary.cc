#include "engine/mc_summary.h"

#include <stdexcept>

namespace perch {

McSummary::McSummary(const Study& study) : study_(study), tallies_(study.controllers.size()) {
  paired_.assign(study.controllers.size(), std::vector<PairedTable>(study.controllers.size(), PairedTable{0, 0, 0, 0}));
}

std::string ViolatedConstraintOf(const std::string& message) {
  const std::string marker = "Violated constraint: ";
  const std::size_t at = message.find(marker);
  return at == std::string::npos ? message : message.substr(at + marker.size());
}

void McSummary::Add(std::span<const RunResult> results) {
  const std::size_t variants = tallies_.size();
  const std::size_t samples = results.size() / variants;
  for (std::size_t j = 0; j < samples; ++j) {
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
      if (r.outcome.kind == OutcomeKind::kWallClockLimit) ++t.wall_clock;
      if (!r.verdict.contact) {
        ++t.no_contact;
        continue;
      }
      ++t.contacts;
      std::size_t failing = 0, last = 0;
      for (std::size_t c = 0; c < kCriterionCount; ++c) {
        if (r.verdict.margins[c] >= 0.0) continue;
        ++t.criterion_failures[c];
        ++failing;
        last = c;
      }
      if (failing == 1) ++t.sole_criterion_failures[last];
    }
    if (invalid != nullptr) {
      ++invalid_samples_;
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

Status McSummary::SetContactEnvelopes(const RepeatableScan& scan) {
  std::vector<Envelope> streams;
  if (Status summarized =
          SummarizeEnvelopes(tallies_.size() * kContactQuantityCount, scan, kEnvelopeProbabilities, &streams);
      !summarized.ok()) {
    return summarized;
  }
  std::vector<ContactEnvelope> envelopes(tallies_.size());
  for (std::size_t k = 0; k < tallies_.size(); ++k) {
    for (std::size_t q = 0; q < kContactQuantityCount; ++q) {
      Envelope& e = streams[ContactStream(k, q)];
      if (e.count != tallies_[k].contacts) {
        return Status::Failure(study_.controllers[k].name + " " + ToString(ContactQuantity(q)) +
                               ": the contact values hold " + std::to_string(e.count) + " contacts, the tally " +
                               std::to_string(tallies_[k].contacts) + " (expected the same samples)");
      }
      envelopes[k][q] = std::move(e);
    }
  }
  envelopes_ = std::move(envelopes);
  return Status::Ok();
}

const ContactEnvelope& McSummary::envelope(std::size_t variant) const {
  if (envelopes_.size() != tallies_.size()) {
    throw std::logic_error("McSummary::envelope: SetContactEnvelopes has not run");
  }
  return envelopes_[variant];
}

}  // namespace perch
