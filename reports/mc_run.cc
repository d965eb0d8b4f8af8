#include "reports/mc_run.h"

#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/batch.h"
#include "engine/exit_codes.h"
#include "reports/mc_summary.h"
#include "reports/output_files.h"
#include "reports/progress.h"
#include "reports/records_csv.h"
#include "sweeps/perturbation_design.h"

namespace perch {
namespace {

class McSink : public BatchSink {
 public:
  McSink(const Study& study, RecordsCsvWriter* records, McSummary* summary, Progress* progress, double halfwidth)
      : study_(study), records_(records), summary_(summary), progress_(progress), halfwidth_(halfwidth) {}

  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    if (!records_->Append(first_index, perturbations, results, &error_)) return SinkVerdict::kFailed;
    summary_->Add(first_index, results);
    done_ = first_index + perturbations.size();
    progress_->Update(done_);
    if (halfwidth_ > 0.0) {
      bool narrow = true;
      for (std::size_t k = 0; k < study_.controllers.size(); ++k) narrow = narrow && summary_->SuccessHalfWidth(k) <= halfwidth_;
      if (narrow) return SinkVerdict::kStop;
    }
    return SinkVerdict::kContinue;
  }
  const std::string& error() const { return error_; }

 private:
  const Study& study_;
  RecordsCsvWriter* records_;
  McSummary* summary_;
  Progress* progress_;
  double halfwidth_;
  std::uint64_t done_ = 0;
  std::string error_;
};

}  // namespace

bool MakeSampleSource(const Study& study, std::uint64_t sample_count,
                      std::function<Perturbation(std::uint64_t)>* draw, std::vector<PerturbationTarget>* columns,
                      std::string* error) {
  columns->clear();
  if (study.has_monte_carlo_perturbations()) {
    auto design = std::make_shared<const PerturbationDesign>(study.monte_carlo, sample_count, study.monte_carlo.seed);
    for (const PerturbationSpec& s : design->specs()) columns->push_back(s.target);
    *draw = [design](std::uint64_t i) { return design->Draw(i); };
    return true;
  }
  if (!study.cases.empty()) {
    for (std::size_t t = 0; t < kPerturbationCount; ++t) {
      for (const Case& c : study.cases) {
        if (c.perturbation[t] != 0.0) {
          columns->push_back(static_cast<PerturbationTarget>(t));
          break;
        }
      }
    }
    const std::vector<Case>* cases = &study.cases;
    *draw = [cases](std::uint64_t i) { return (*cases)[i].perturbation; };
    return true;
  }
  *error = study.source + ": the study has neither monte_carlo.perturbations nor cases: nothing to sample";
  return false;
}

McResult RunMonteCarlo(const Study& study, const McOptions& options) {
  McResult result;
  const bool cases_only = !study.has_monte_carlo_perturbations();
  std::uint64_t samples = cases_only ? study.cases.size() : static_cast<std::uint64_t>(study.monte_carlo.samples);
  if (options.until_halfwidth > 0.0) {
    if (!cases_only && study.monte_carlo.sampler == SamplerKind::kLatinHypercube) {
      std::cerr << "perch: --until-halfwidth needs a prefix-stable sampler (pseudo_random or sobol); "
                   "latin_hypercube depends on the sample count\n";
      result.exit_code = kExitBadInput;
      return result;
    }
    if (!cases_only) samples = options.max_samples;
  }
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  if (!MakeSampleSource(study, samples, &draw, &columns, &error)) {
    std::cerr << "perch: invalid study: " << error << "\n";
    result.exit_code = kExitBadInput;
    return result;
  }
  if (!EnsureDirectory(options.out_dir, &error) ||
      !WriteFileAtomically(options.out_dir + "/study.resolved.yaml", study.resolved_yaml, &error)) {
    std::cerr << "perch: " << error << "\n";
    result.exit_code = kExitRuntimeFailure;
    return result;
  }
  RecordsCsvWriter records;
  if (!records.Open(options.out_dir + "/records.csv", study, columns, &error)) {
    std::cerr << "perch: " << error << "\n";
    result.exit_code = kExitRuntimeFailure;
    return result;
  }
  McSummary summary(study);
  Progress progress("perch mc " + study.name, samples, options.quiet);
  McSink sink(study, &records, &summary, &progress, options.until_halfwidth);
  BatchOptions batch;
  batch.sample_count = samples;
  batch.threads = options.threads;
  batch.block_size = options.block_size;
  batch.stop = options.stop;
  const BatchReport report = RunBatch(study, draw, batch, &sink);
  progress.Finish(report.samples_done);
  if (report.sink_failed || !records.Close(&error)) {
    std::cerr << "perch: " << (report.sink_failed ? sink.error() : error) << "\n";
    result.exit_code = kExitRuntimeFailure;
    return result;
  }

  McSummary::Provenance provenance;
  provenance.config_hash = ConfigHash(study.resolved_yaml);
  provenance.engine_version = options.engine_version;
  provenance.seed = study.monte_carlo.seed;
  provenance.sampler = cases_only ? "cases" : ToString(study.monte_carlo.sampler);
  provenance.samples_requested = samples;
  provenance.complete = !report.interrupted;
  nlohmann::json json = summary.ToJson(provenance);
  if (options.until_halfwidth > 0.0) {
    json["until_halfwidth"] = {{"target", options.until_halfwidth},
                               {"reached", report.stopped_by_sink},
                               {"samples_used", report.samples_done}};
  }
  nlohmann::json info = {{"wall_seconds", report.wall_seconds},
                         {"threads", report.threads},
                         {"hardware_threads", std::thread::hardware_concurrency()},
                         {"samples", report.samples_done},
                         {"runs_per_second", report.wall_seconds > 0
                                                 ? report.samples_done * study.controllers.size() / report.wall_seconds
                                                 : 0.0},
                         {"interrupted", report.interrupted}};
  if (!WriteFileAtomically(options.out_dir + "/summary.json", json.dump(2) + "\n", &error) ||
      !WriteFileAtomically(options.out_dir + "/run_info.json", info.dump(2) + "\n", &error)) {
    std::cerr << "perch: " << error << "\n";
    result.exit_code = kExitRuntimeFailure;
    return result;
  }
  result.samples_done = report.samples_done;
  result.interrupted = report.interrupted;
  result.summary_text = summary.ToText();
  if (options.until_halfwidth > 0.0) {
    result.summary_text += "until-halfwidth " + std::to_string(options.until_halfwidth) + ": " +
                           (report.stopped_by_sink ? "reached" : "NOT reached") + " after " +
                           std::to_string(report.samples_done) + " samples\n";
  }
  result.exit_code = report.interrupted ? kExitInterrupted : kExitSuccess;
  return result;
}

}  // namespace perch
