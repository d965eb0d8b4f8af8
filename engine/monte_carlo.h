// The Monte Carlo run as a library: which samples a run covers (the whole study, a shard, or an
// open-ended prefix for --until-halfwidth), the map from sample index to perturbation, and the run
// itself over threads and MPI ranks. Finished blocks reach a McRecordSink in sample order and the
// McSummary block by block, so what is stored and summarised never depends on threads, ranks or
// completion order. Under mpirun rank r runs blocks r, r + N, r + 2N, ...; each rank encodes its
// blocks with the sink, and rank 0 decodes the others' and stores every block in order. It knows no
// files and prints nothing: reports/files/run_folder.h is the sink of `perch mc`, cli/ the caller.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/batch.h"
#include "engine/core/status.h"
#include "engine/mc_summary.h"
#include "engine/run_control.h"
#include "engine/study/study.h"

namespace perch {

class McRanks;

using SampleSource = std::function<Perturbation(std::uint64_t)>;

struct McOptions {
  // Threads, samples per block (and per stored chunk), the stop flag (stop after the current block)
  // and the progress, updated on rank 0 after every stored block with one past its last sample.
  RunControl control;
  double until_halfwidth = 0.0;          // > 0: add samples until every variant's Wilson half-width <= this
  std::uint64_t max_samples = 10000000;  // the cap for until_halfwidth
  int shard_index = 0;                   // 1-based shard of `--shard K/N`; 0: the whole study
  int shard_count = 0;
  McRanks* ranks = nullptr;              // MPI ranks; null: this process alone
};

// The samples of one run: indices [first, end) of a design of `samples` samples.
struct McRange {
  std::uint64_t samples = 0;
  std::uint64_t first = 0;
  std::uint64_t end = 0;
  bool cases_only = false;  // the study's explicit cases are the samples
};

// Checks the options against the study (and the rank count) and gives the range they define.
Status ResolveMcRange(const Study& study, const McOptions& options, McRange* range);

// The map from sample index to perturbation of the study (sampled design, or its cases in order)
// and the perturbation targets that vary; bad input when the study defines neither.
Status MakeSampleSource(const Study& study, std::uint64_t sample_count, SampleSource* draw,
                        std::vector<PerturbationTarget>* columns);

// The study's explicit cases, in order, as the samples (a case's index is its sample index) and the
// targets any case sets; bad input when the study has no cases.
Status MakeCaseSource(const Study& study, SampleSource* draw, std::vector<PerturbationTarget>* columns);

// Samples [first, end) of shard `index` (1-based) of `count` over `samples` samples.
void ShardRange(std::uint64_t samples, int index, int count, std::uint64_t* first, std::uint64_t* end);

// Where a run's finished blocks go. Encode runs on every rank; Decode and Store on rank 0 only.
class McRecordSink {
 public:
  virtual ~McRecordSink() = default;
  // The bytes that stand for a block (perturbations[j] and results[j * variants + k] belong to
  // sample first + j and variant k), as a rank sends it to rank 0.
  virtual void Encode(std::uint64_t first, std::span<const Perturbation> perturbations,
                      std::span<const RunResult> results, std::string* bytes) = 0;
  // The results back from those bytes; not ok when they are malformed.
  virtual Status Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results,
                        std::uint64_t* samples) = 0;
  // Keeps a block (its bytes and its results, as above); blocks come in sample order. Not ok (e.g.
  // a failure: disk full) stops the run.
  virtual Status Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
                       std::span<const RunResult> results) = 0;
};

struct McRunReport {
  std::uint64_t done = 0;           // one past the last sample stored (absolute index)
  bool interrupted = false;         // stopped by options.control.stop
  bool stopped_by_halfwidth = false;
  bool failed = false;              // the sink refused a block (sink_status says why); rank 0 only
  Status sink_status;
  double wall_seconds = 0.0;
  int threads = 0;
};

// A record sink that also knows what a run already holds and how it ends: the run folder of
// `perch mc` (reports/files/run_folder.h) or the Python module's memory. Prepare runs on every rank (each
// encodes its blocks), Open and Close on rank 0 only.
class McStore : public McRecordSink {
 public:
  // Once the columns that vary are known, before anything is encoded.
  virtual void Prepare(const std::vector<PerturbationTarget>& columns) = 0;
  // Before the run: a fresh start (*start = range.first) or a resume (*start past it, *summary
  // holding the samples before *start).
  virtual Status Open(const McRange& range, McSummary* summary, std::uint64_t* start) = 0;
  // After the run: the records closed and the contact envelopes of *summary set.
  virtual Status Close(McSummary* summary) = 0;
};

// What RunMonteCarloStudy ran.
struct McStudyRun {
  McRange range;
  std::uint64_t start = 0;  // the first sample this call ran (past range.first when resumed)
  McRunReport report;
  bool root = true;         // rank 0: it stored the blocks and holds the whole summary
};

// The Monte Carlo run of a study into a store: the range of the options, the study's sample source,
// the store opened on rank 0 (its start shared with every rank), the run, and the store closed on
// rank 0. Bad options or a study with nothing to sample are bad input; a store that refuses a block
// or cannot close is a failure (the message is rank 0's; the other ranks return its code only). An
// interrupted run is ok, with run->report.interrupted set.
Status RunMonteCarloStudy(const Study& study, const McOptions& options, McStore* store, McSummary* summary,
                          McStudyRun* run);

// Runs samples [start, range.end) (start > range.first when resuming) through every controller,
// adding each block to *summary and storing it in *sink on rank 0. `summary` may already hold the
// samples before `start`; when they reach until_halfwidth nothing is run.
McRunReport RunMonteCarlo(const Study& study, const McOptions& options, const McRange& range, std::uint64_t start,
                          const SampleSource& draw, McRecordSink* sink, McSummary* summary);

}  // namespace perch
