#include "reports/gate/gate_record.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "controllers/registry.h"
#include "engine/batch.h"
#include "engine/contact_quantities.h"
#include "engine/core/statistics.h"
#include "engine/study/gate_spec.h"
#include "engine/monte_carlo.h"
#include "reports/gate/gate.h"

namespace perch {
namespace {

// Collects, per variant, the success bit, the outcome and the contact values of every sample.
class GateSink : public BatchSink {
 public:
  struct Variant {
    std::vector<std::uint8_t> success;
    std::map<std::string, std::int64_t> outcomes;
    std::array<std::vector<double>, kContactQuantityCount> contact_values;
  };

  GateSink(std::size_t variants, std::uint64_t samples) : variants_(variants) {
    for (Variant& v : variants_) v.success.reserve(samples);
  }

  SinkVerdict ConsumeBlock(std::uint64_t, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::size_t k_count = variants_.size();
    for (std::size_t j = 0; j < perturbations.size(); ++j) {
      for (std::size_t k = 0; k < k_count; ++k) {
        const RunResult& r = results[j * k_count + k];
        Variant& v = variants_[k];
        v.success.push_back(r.verdict.success ? 1 : 0);
        ++v.outcomes[ToString(r.outcome.kind)];
        if (!r.verdict.contact) continue;
        const ContactValues values = ContactQuantities(r.outcome);
        for (std::size_t q = 0; q < kContactQuantityCount; ++q) v.contact_values[q].push_back(values[q]);
      }
    }
    return SinkVerdict::kContinue;
  }

  std::vector<Variant>& variants() { return variants_; }

 private:
  std::vector<Variant> variants_;
};

// The quantile keys the record keeps: the baseline's defaults and every one study.gate names, sorted.
std::vector<std::string> EnvelopeKeys(const GateSpec& gate) {
  std::vector<std::string> keys = DefaultBaselineQuantiles();
  for (const EnvelopeTolerance& t : gate.envelope) {
    if (std::find(keys.begin(), keys.end(), t.quantile) == keys.end()) keys.push_back(t.quantile);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// One variant's record from what the sink collected (its vectors are moved or sorted in place).
void FillVariantRecord(std::uint64_t samples, const std::vector<std::string>& keys, GateSink::Variant* collected,
                       VariantRecord* v) {
  v->samples = static_cast<std::int64_t>(samples);
  v->success = std::move(collected->success);
  v->successes = std::count(v->success.begin(), v->success.end(), std::uint8_t{1});
  v->outcomes = collected->outcomes;
  v->contacts = v->outcomes.count("contact") ? v->outcomes["contact"] : 0;
  v->solver_failures = 0;
  for (OutcomeKind kind : {OutcomeKind::kTooManySteps, OutcomeKind::kNonFinite, OutcomeKind::kSolverFailure}) {
    const auto it = v->outcomes.find(ToString(kind));
    if (it != v->outcomes.end()) v->solver_failures += it->second;
  }
  for (std::size_t q = 0; q < kContactQuantityCount; ++q) {
    std::vector<double>& values = collected->contact_values[q];
    if (values.empty()) continue;
    std::sort(values.begin(), values.end());
    for (const std::string& key : keys) {
      double p = 0.0;
      ParseQuantileKey(key, &p);
      v->envelope[ToString(ContactQuantity(q))][key] = EstimateQuantile(values, p).value;
    }
  }
}

}  // namespace

Status GateRecordSkeleton(const Study& study, const std::string& engine_version, GateRecord* record) {
  GateRecord r;
  r.study = study.name;
  r.engine_version = engine_version;
  if (Status s = IdentifySampleSet(study, &r.identity); !s.ok()) return s;
  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    VariantRecord v;
    v.name = study.controllers[k].name;
    v.type = study.controllers[k].type;
    v.options_hash = VariantOptionsHash(study, k);
    v.plugin = PluginOfControllerType(v.type);
    for (const InputFile& input : study.input_files) {
      if (!v.plugin.empty() && input.opened == v.plugin) v.plugin_hash = input.hash;
    }
    r.variants.push_back(v);
  }
  *record = std::move(r);
  return Status::Ok();
}

Status RecordGateStudy(const Study& study, const GateRunOptions& options, const std::string& engine_version,
                       GateRecord* record, bool* interrupted) {
  *interrupted = false;
  if (Status status = GateRecordSkeleton(study, engine_version, record); !status.ok()) return status;
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  const auto samples = static_cast<std::uint64_t>(record->identity.samples);
  if (Status s = MakeSampleSource(study, samples, &draw, &columns); !s.ok()) return s;
  GateSink sink(study.controllers.size(), samples);
  BatchOptions batch;
  batch.sample_count = samples;
  batch.control.threads = options.control.threads;
  batch.control.stop = options.control.stop;
  const BatchReport report = RunBatch(study, draw, batch, &sink);
  if (report.interrupted || report.samples_done != samples) {
    *interrupted = true;
    return Status::Ok();
  }
  const std::vector<std::string> keys = EnvelopeKeys(study.gate);
  for (std::size_t k = 0; k < record->variants.size(); ++k) {
    FillVariantRecord(samples, keys, &sink.variants()[k], &record->variants[k]);
  }
  return Status::Ok();
}

}  // namespace perch
