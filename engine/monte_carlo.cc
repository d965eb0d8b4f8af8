#include "engine/monte_carlo.h"

#include <memory>

#include "engine/mpi_ranks.h"
#include "engine/sampling/perturbation_design.h"

namespace perch {
namespace {

// Rank 0's end of the pipeline: takes finished blocks in sample order, stores them, adds them to
// the summary and decides whether --until-halfwidth is reached.
class BlockWriter {
 public:
  BlockWriter(const Study& study, McRecordSink* sink, McSummary* summary, ProgressReporter* progress,
              double halfwidth, std::uint64_t next_sample)
      : study_(study), sink_(sink), summary_(summary), progress_(progress), halfwidth_(halfwidth),
        next_(next_sample) {}

  SinkVerdict Write(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
                    std::span<const RunResult> results) {
    status_ = sink_->Store(first, samples, bytes, results);
    if (!status_.ok()) return SinkVerdict::kFailed;
    summary_->Add(results);
    next_ = first + samples;
    if (progress_ != nullptr) progress_->Update(next_);
    return Narrow() ? SinkVerdict::kStop : SinkVerdict::kContinue;
  }
  bool Narrow() const {
    if (halfwidth_ <= 0.0) return false;
    bool narrow = true;
    for (std::size_t k = 0; k < study_.controllers.size(); ++k) narrow = narrow && summary_->SuccessHalfWidth(k) <= halfwidth_;
    return narrow;
  }
  McRecordSink* sink() const { return sink_; }
  std::uint64_t next() const { return next_; }
  const Status& status() const { return status_; }
  void set_status(Status status) { status_ = std::move(status); }

 private:
  const Study& study_;
  McRecordSink* sink_;
  McSummary* summary_;
  ProgressReporter* progress_;
  double halfwidth_;
  std::uint64_t next_;
  Status status_;  // why the sink refused a block
};

// The whole run in this process: local indices are global ones.
class LocalSink : public BatchSink {
 public:
  explicit LocalSink(BlockWriter* writer) : writer_(writer) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    bytes_.clear();
    writer_->sink()->Encode(first_index, perturbations, results, &bytes_);
    return writer_->Write(first_index, perturbations.size(), bytes_, results);
  }

 private:
  BlockWriter* writer_;
  std::string bytes_;
};

// MPI: global blocks of `block` samples from `start`; rank r owns blocks r, r + N, ... and runs them
// as its local index space [0, LocalCount), block by block.
struct BlockPlan {
  std::uint64_t start = 0, end = 0, block = 1;
  int ranks = 1;
  std::uint64_t Blocks() const { return end > start ? (end - start + block - 1) / block : 0; }
  std::uint64_t GlobalFirst(int rank, std::uint64_t local_index) const {
    return start + ((local_index / block) * ranks + rank) * block + local_index % block;
  }
  std::uint64_t LocalCount(int rank) const {
    const std::uint64_t blocks = Blocks();
    if (blocks <= static_cast<std::uint64_t>(rank)) return 0;
    const std::uint64_t owned = (blocks - rank + ranks - 1) / ranks;
    std::uint64_t count = owned * block;
    if ((blocks - 1) % ranks == static_cast<std::uint64_t>(rank)) count -= blocks * block - (end - start);
    return count;
  }
};

class MpiRootSink : public BatchSink {
 public:
  MpiRootSink(const BlockPlan& plan, McRanks* ranks, BlockWriter* writer) : plan_(plan), ranks_(ranks), writer_(writer) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::uint64_t own_block = (first_index / plan_.block) * plan_.ranks;
    const SinkVerdict drained = DrainUntil(own_block);
    if (drained != SinkVerdict::kContinue) return drained;
    const std::uint64_t global = plan_.start + own_block * plan_.block;
    bytes_.clear();
    writer_->sink()->Encode(global, perturbations, results, &bytes_);
    next_block_ = own_block + 1;
    return writer_->Write(global, perturbations.size(), bytes_, results);
  }
  // Receives and stores the other ranks' blocks up to (not including) global block `until`.
  SinkVerdict DrainUntil(std::uint64_t until) {
    while (next_block_ < until) {
      const int from = static_cast<int>(next_block_ % plan_.ranks);
      std::uint64_t first = 0, samples = 0;
      ranks_->ReceiveBlock(from, &first, &samples, &bytes_);
      results_.clear();
      std::uint64_t decoded = 0;
      Status decoding;
      if (first != plan_.start + next_block_ * plan_.block ||
          !(decoding = writer_->sink()->Decode(first, bytes_, &results_, &decoded)).ok() || decoded != samples) {
        // Ranks of one run send what rank 0 decodes: a malformed block is perch's defect.
        writer_->set_status(Status::Internal("block from rank " + std::to_string(from) +
                                             " is malformed: " + decoding.message));
        return SinkVerdict::kFailed;
      }
      ++next_block_;
      const SinkVerdict verdict = writer_->Write(first, samples, bytes_, results_);
      if (verdict != SinkVerdict::kContinue) return verdict;
    }
    return SinkVerdict::kContinue;
  }

 private:
  BlockPlan plan_;
  McRanks* ranks_;
  BlockWriter* writer_;
  std::uint64_t next_block_ = 0;
  std::string bytes_;
  std::vector<RunResult> results_;
};

class MpiWorkerSink : public BatchSink {
 public:
  MpiWorkerSink(const BlockPlan& plan, McRanks* ranks, McRecordSink* sink) : plan_(plan), ranks_(ranks), sink_(sink) {}
  SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                           std::span<const RunResult> results) override {
    const std::uint64_t global = plan_.GlobalFirst(ranks_->rank(), first_index);
    bytes_.clear();
    sink_->Encode(global, perturbations, results, &bytes_);
    ranks_->SendBlock(global, perturbations.size(), bytes_);
    return SinkVerdict::kContinue;
  }

 private:
  BlockPlan plan_;
  McRanks* ranks_;
  McRecordSink* sink_;
  std::string bytes_;
};

// Ctrl-C under mpirun is mpirun's to handle (it ends every rank); --resume continues such a run.
BatchReport RunOverRanks(const Study& study, const SampleSource& draw, const BlockPlan& plan, McRanks& ranks,
                         BatchOptions batch, BlockWriter* writer, McRecordSink* sink) {
  batch.first_sample = 0;
  batch.sample_count = plan.LocalCount(ranks.rank());
  const auto local_draw = [&](std::uint64_t local) { return draw(plan.GlobalFirst(ranks.rank(), local)); };
  // The run index too is the global sample's: it selects a discrete flight computer's sensor noise,
  // which would otherwise follow the rank's local numbering and differ from the threaded run.
  batch.run_index = [&](std::uint64_t local) { return plan.GlobalFirst(ranks.rank(), local); };
  if (ranks.rank() != 0) {
    MpiWorkerSink worker(plan, &ranks, sink);
    return RunBatch(study, local_draw, batch, &worker);
  }
  MpiRootSink root(plan, &ranks, writer);
  BatchReport report = RunBatch(study, local_draw, batch, &root);
  if (!report.sink_failed && root.DrainUntil(plan.Blocks()) == SinkVerdict::kFailed) report.sink_failed = true;
  return report;
}

}  // namespace

void ShardRange(std::uint64_t samples, int index, int count, std::uint64_t* first, std::uint64_t* end) {
  // samples <= 2^40 and count <= 2^20 keep the products inside 64 bits.
  *first = samples * static_cast<std::uint64_t>(index - 1) / static_cast<std::uint64_t>(count);
  *end = samples * static_cast<std::uint64_t>(index) / static_cast<std::uint64_t>(count);
}

Status MakeSampleSource(const Study& study, std::uint64_t sample_count, SampleSource* draw,
                        std::vector<PerturbationTarget>* columns) {
  columns->clear();
  if (study.has_monte_carlo_perturbations()) {
    auto design = std::make_shared<const PerturbationDesign>(study.monte_carlo, sample_count, study.monte_carlo.seed);
    for (const PerturbationSpec& s : design->specs()) columns->push_back(s.target);
    *draw = [design](std::uint64_t i) { return design->Draw(i); };
    return Status::Ok();
  }
  if (!study.cases.empty()) return MakeCaseSource(study, draw, columns);
  return Status::BadInput(study.source +
                          ": the study has neither monte_carlo.perturbations nor cases: nothing to sample");
}

Status MakeCaseSource(const Study& study, SampleSource* draw, std::vector<PerturbationTarget>* columns) {
  columns->clear();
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
    return Status::Ok();
  }
  return Status::BadInput(study.source + ": the study has no cases");
}

Status ResolveMcRange(const Study& study, const McOptions& options, McRange* range) {
  const int ranks = options.ranks != nullptr ? options.ranks->size() : 1;
  range->cases_only = !study.has_monte_carlo_perturbations();
  const bool sharded = options.shard_count > 0;
  range->samples = range->cases_only ? study.cases.size() : static_cast<std::uint64_t>(study.monte_carlo.samples);
  if (options.until_halfwidth > 0.0) {
    if (!range->cases_only && study.monte_carlo.sampler == SamplerKind::kLatinHypercube) {
      return Status::BadInput("--until-halfwidth needs a prefix-stable sampler (pseudo_random or sobol); "
                              "latin_hypercube depends on the sample count");
    }
    if (sharded || ranks > 1) {
      return Status::BadInput("--until-halfwidth decides after each block whether to go on, so it runs in one "
                              "process only: not with --shard or under mpirun");
    }
    if (!range->cases_only) range->samples = options.max_samples;
  }
  if (sharded && (options.shard_index < 1 || options.shard_index > options.shard_count ||
                  options.shard_count > (1 << 20))) {
    return Status::BadInput("--shard " + std::to_string(options.shard_index) + "/" +
                            std::to_string(options.shard_count) + ". Violated constraint: 1 <= K <= N <= 2^20");
  }
  range->first = 0;
  range->end = range->samples;
  if (sharded) ShardRange(range->samples, options.shard_index, options.shard_count, &range->first, &range->end);
  return Status::Ok();
}

McRunReport RunMonteCarlo(const Study& study, const McOptions& options, const McRange& range, std::uint64_t start,
                          const SampleSource& draw, McRecordSink* sink, McSummary* summary) {
  McRanks single(false);  // a single rank, used when the caller gave none
  McRanks& ranks = options.ranks != nullptr ? *options.ranks : single;
  const bool root = ranks.rank() == 0;
  BlockWriter writer(study, sink, summary, options.control.progress, options.until_halfwidth, start);
  BatchOptions batch;
  batch.control.threads = options.control.threads;
  batch.control.block_size = std::max<std::uint64_t>(1, options.control.block_size);
  BatchReport report;
  if (root && writer.Narrow()) {
    report.stopped_by_sink = true;
  } else if (ranks.size() == 1) {
    batch.first_sample = start;
    batch.sample_count = range.end - start;
    batch.control.stop = options.control.stop;
    LocalSink local(&writer);
    report = RunBatch(study, draw, batch, &local);
  } else {
    const BlockPlan plan{start, range.end, batch.control.block_size, ranks.size()};
    report = RunOverRanks(study, draw, plan, ranks, batch, &writer, sink);
  }
  McRunReport result;
  result.done = writer.next();
  result.interrupted = report.interrupted;
  result.stopped_by_halfwidth = report.stopped_by_sink;
  result.failed = report.sink_failed;
  result.sink_status = writer.status();
  result.wall_seconds = report.wall_seconds;
  result.threads = report.threads;
  return result;
}

Status RunMonteCarloStudy(const Study& study, const McOptions& options, McStore* store, McSummary* summary,
                          McStudyRun* run) {
  if (Status s = CheckRunControl(options.control); !s.ok()) return s;
  McRanks single(false);
  McRanks& ranks = options.ranks != nullptr ? *options.ranks : single;
  McOptions ranked = options;
  ranked.ranks = &ranks;
  run->root = ranks.rank() == 0;
  if (Status s = ResolveMcRange(study, ranked, &run->range); !s.ok()) return s;
  SampleSource draw;
  std::vector<PerturbationTarget> columns;
  if (Status s = MakeSampleSource(study, run->range.samples, &draw, &columns); !s.ok()) {
    return s.Prefixed("invalid study");
  }
  store->Prepare(columns);
  // Rank 0 opens the store (fresh, forced or resumed) and tells the others where to start.
  Status status;
  std::uint64_t shared[2] = {0, run->range.first};
  if (run->root) {
    status = store->Open(run->range, summary, &shared[1]);
    shared[0] = static_cast<std::uint64_t>(status.code);
  }
  ranks.Broadcast(shared, 2);
  run->start = shared[1];
  if (!run->root) status.code = static_cast<StatusCode>(shared[0]);
  if (!status.ok()) return status;
  ProgressReporter* progress = run->root ? options.control.progress : nullptr;  // rank 0 alone says how far
  ranked.control.progress = progress;
  if (progress != nullptr) progress->Start("perch mc " + study.name, run->range.end);
  run->report = RunMonteCarlo(study, ranked, run->range, run->start, draw, store, summary);
  if (!run->root) return Status::Ok();  // rank 0 stores and closes
  if (progress != nullptr) progress->Finish(run->report.done);
  if (run->report.failed) return run->report.sink_status;
  return store->Close(summary);
}

}  // namespace perch
