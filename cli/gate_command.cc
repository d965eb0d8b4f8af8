#include "cli/gate_command.h"
#include "cli/commands.h"

#include <algorithm>
#include <iostream>
#include <memory>

#include "engine/batch.h"
#include "cli/exit_codes.h"
#include "reports/gate.h"
#include "engine/monte_carlo.h"
#include "engine/study_reader.h"
#include "engine/mc_summary.h"
#include "reports/output_files.h"
#include "engine/core/statistics.h"

namespace perch {
namespace {

// Collects, per variant, the success bit, the outcome and the contact values of every sample.
class GateSink : public BatchSink {
 public:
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
        const State& s = r.outcome.state;
        const double values[kEnvelopeQuantityCount] = {s[kU], s[kW], s[kPitch], s[kQ], s[kZ], r.outcome.time_s};
        for (std::size_t q = 0; q < kEnvelopeQuantityCount; ++q) v.contact_values[q].push_back(values[q]);
      }
    }
    return SinkVerdict::kContinue;
  }

  struct Variant {
    std::vector<std::uint8_t> success;
    std::map<std::string, std::int64_t> outcomes;
    std::array<std::vector<double>, kEnvelopeQuantityCount> contact_values;
  };
  std::vector<Variant>& variants() { return variants_; }

 private:
  std::vector<Variant> variants_;
};

// The record of a study before it runs: identity and variant names, enough to check a baseline.
bool SkeletonRecord(const Study& study, const std::string& engine_version, GateRecord* record, std::string* error) {
  GateRecord r;
  r.study = study.name;
  r.engine_version = engine_version;
  if (!IdentifySampleSet(study, &r.identity, error)) return false;
  for (std::size_t k = 0; k < study.controllers.size(); ++k) {
    VariantRecord v;
    v.name = study.controllers[k].name;
    v.type = study.controllers[k].type;
    v.options_hash = VariantOptionsHash(study, k);
    r.variants.push_back(v);
  }
  *record = std::move(r);
  return true;
}

std::string Describe(const SampleSetIdentity& id) {
  return std::to_string(id.samples) + " samples, " + id.sampler + ", seed " + std::to_string(id.seed) +
         ", study hash " + id.study_hash;
}

}  // namespace

bool RecordGateStudy(const Study& study, int threads, const std::atomic<bool>* stop, const std::string& engine_version,
                     GateRecord* record) {
  std::string error;
  if (!SkeletonRecord(study, engine_version, record, &error)) throw std::invalid_argument(error);
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  const auto samples = static_cast<std::uint64_t>(record->identity.samples);
  if (!MakeSampleSource(study, samples, &draw, &columns, &error)) throw std::invalid_argument(error);
  GateSink sink(study.controllers.size(), samples);
  BatchOptions batch;
  batch.sample_count = samples;
  batch.threads = threads;
  batch.stop = stop;
  const BatchReport report = RunBatch(study, draw, batch, &sink);
  if (report.interrupted || report.samples_done != samples) return false;

  std::vector<std::string> keys = DefaultBaselineQuantiles();
  for (const EnvelopeTolerance& t : study.gate.envelope) {
    if (std::find(keys.begin(), keys.end(), t.quantile) == keys.end()) keys.push_back(t.quantile);
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t k = 0; k < record->variants.size(); ++k) {
    VariantRecord& v = record->variants[k];
    GateSink::Variant& collected = sink.variants()[k];
    v.samples = static_cast<std::int64_t>(samples);
    v.success = std::move(collected.success);
    v.successes = std::count(v.success.begin(), v.success.end(), std::uint8_t{1});
    v.outcomes = collected.outcomes;
    v.contacts = v.outcomes.count("contact") ? v.outcomes["contact"] : 0;
    v.solver_failures = 0;
    for (OutcomeKind kind : {OutcomeKind::kTooManySteps, OutcomeKind::kNonFinite, OutcomeKind::kSolverFailure}) {
      const auto it = v.outcomes.find(ToString(kind));
      if (it != v.outcomes.end()) v.solver_failures += it->second;
    }
    for (std::size_t q = 0; q < kEnvelopeQuantityCount; ++q) {
      std::vector<double>& values = collected.contact_values[q];
      if (values.empty()) continue;
      std::sort(values.begin(), values.end());
      for (const std::string& key : keys) {
        double p = 0.0;
        ParseQuantileKey(key, &p);
        v.envelope[ToString(EnvelopeQuantity(q))][key] = EstimateQuantile(values, p).value;
      }
    }
  }
  return true;
}

int RunGate(const GateArguments& args, const std::string& engine_version, const std::atomic<bool>* stop,
            std::ostream& out, std::ostream& err) {
  if (!args.baseline.empty() && !args.update_baseline.empty()) {
    err << "perch gate: --baseline and --update-baseline exclude each other\n";
    return kExitBadInput;
  }
  if (args.counts_only && args.update_baseline.empty()) {
    err << "perch gate: --counts-only applies to --update-baseline only\n";
    return kExitBadInput;
  }
  Study study;
  std::string error;
  if (!LoadStudyFromFile(args.config, &study, &error)) {
    err << "perch gate: invalid study: " << error << "\n";
    return kExitBadInput;
  }
  const bool updating = !args.update_baseline.empty();
  if (!updating && args.baseline.empty() && !study.gate.has_ab()) {
    err << "perch gate: nothing to compare: give --baseline FILE, or name gate.reference and gate.candidate in "
        << args.config << " (or write a baseline with --update-baseline FILE)\n";
    return kExitBadInput;
  }
  GateRecord current;
  if (!SkeletonRecord(study, engine_version, &current, &error)) {
    err << "perch gate: invalid study: " << error << "\n";
    return kExitBadInput;
  }
  GateRecord baseline;
  if (!args.baseline.empty()) {
    if (!ReadBaselineFile(args.baseline, &baseline, &error) ||
        !CheckSameSampleSet(baseline, current.identity, args.baseline, args.config, &error) ||
        !CheckComparable(study.gate, baseline, current, args.baseline, &error)) {
      err << "perch gate: bad baseline: " << error << "\n";
      return kExitBadInput;
    }
  }

  if (!RecordGateStudy(study, args.threads, stop, engine_version, &current)) {
    err << "perch gate: interrupted; nothing compared or written\n";
    return kExitInterrupted;
  }

  if (updating) {
    const std::string text = BaselineToJson(current, !args.counts_only);
    if (!WriteFileAtomically(args.update_baseline, text, &error)) {
      err << "perch gate: " << error << "\n";
      return kExitRuntimeFailure;
    }
    out << "perch gate: wrote baseline " << args.update_baseline << " (" << Describe(current.identity) << "; "
        << (args.counts_only ? "counts only" : "per-sample outcomes") << ", " << text.size() << " bytes)\n";
    for (const VariantRecord& v : current.variants) {
      out << "  " << v.name << ": success " << v.successes << "/" << v.samples << ", contacts " << v.contacts
          << ", solver failures " << v.solver_failures << "\n";
    }
    return kExitSuccess;
  }

  GateReport report;
  report.title = "perch gate " + args.config + " (" + Describe(current.identity) + ")";
  if (!args.baseline.empty()) {
    const bool paired = std::all_of(baseline.variants.begin(), baseline.variants.end(),
                                    [](const VariantRecord& v) { return v.has_per_sample_outcomes(); });
    report.title += "\n  against baseline " + args.baseline + " (engine " + baseline.engine_version + ", now " +
                    engine_version + "; " +
                    (paired ? "per-sample outcomes: paired one-sided McNemar"
                            : "counts only: two-proportion lower bound") +
                    "); \"(changed)\": the variant's options differ from the baseline's";
    CompareWithBaseline(study.gate, baseline, current, &report);
  }
  if (study.gate.has_ab()) {
    report.title += "\n  A/B: " + study.gate.candidate + " against " + study.gate.reference + " on the same samples";
    CompareCandidate(study.gate, *current.Find(study.gate.reference), *current.Find(study.gate.candidate), &report);
  }
  out << report.ToText();
  if (!args.report.empty() && !WriteFileAtomically(args.report, report.ToJson().dump(2) + "\n", &error)) {
    err << "perch gate: " << error << "\n";
    return kExitRuntimeFailure;
  }
  return report.passed() ? kExitSuccess : kExitCheckFailed;
}

void AddGateCommand(CLI::App& app, const CliContext& context, CommandList* commands) {
  auto args = std::make_shared<GateArguments>();
  CLI::App* gate = app.add_subcommand(
      "gate", "Regression gate for controller changes: run the study's samples (fixed seed, common random numbers) "
              "through every controller variant and compare with a stored baseline (--baseline) and/or gate "
              "gate.candidate against gate.reference; or write a new baseline (--update-baseline). Exit 0 within "
              "bounds, 1 regression (with a table), 2 bad input (study, missing, corrupted or mismatched baseline). "
              "docs/gate.md explains the tests.");
  gate->add_option("config", args->config, "Gate study YAML file (e.g. configs/gate.yaml)")->required();
  CLI::Option* baseline = gate->add_option("--baseline", args->baseline, "Baseline JSON to compare against");
  CLI::Option* update = gate->add_option("--update-baseline", args->update_baseline,
                                         "Write a baseline of the current controllers to this file instead of "
                                         "comparing");
  baseline->excludes(update);
  gate->add_flag("--counts-only", args->counts_only,
                 "With --update-baseline: store counts and quantiles only, no per-sample outcomes (the gate then "
                 "uses the two-proportion bound instead of McNemar)")
      ->needs(update);
  gate->add_option("--report", args->report, "Also write the verdict table as JSON to this file");
  gate->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  const std::string version = context.engine_version;
  const std::atomic<bool>* stop = context.stop;
  commands->Add(gate, [args, version, stop] { return RunGate(*args, version, stop, std::cout, std::cerr); });
}

}  // namespace perch
