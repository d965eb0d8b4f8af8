#include "engine/case_runs.h"

#include <span>

#include "engine/batch.h"
#include "engine/monte_carlo.h"

namespace perch {
namespace {

// Keeps every block's results; blocks arrive in case order, so appending keeps case-major order.
class CaseCollector : public BatchSink {
 public:
  explicit CaseCollector(const Study& study) : study_(study) {}

  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::size_t variants = study_.controllers.size();
    for (std::size_t j = 0; j < perturbations.size(); ++j) {
      const Case& c = study_.cases[first_index + j];
      for (std::size_t k = 0; k < variants; ++k) {
        results_.push_back({c.name, study_.controllers[k].name, results[j * variants + k]});
      }
    }
    return SinkVerdict::kContinue;
  }

  std::vector<CaseResult> Take() { return std::move(results_); }

 private:
  const Study& study_;
  std::vector<CaseResult> results_;
};

}  // namespace

std::vector<CaseResult> RunCases(const Study& study, int threads) {
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  if (!MakeCaseSource(study, &draw, &columns).ok()) return {};  // no cases: nothing to run
  BatchOptions options;
  options.sample_count = study.cases.size();
  options.control.threads = threads;
  CaseCollector collector(study);
  RunBatch(study, draw, options, &collector);
  return collector.Take();
}

}  // namespace perch
