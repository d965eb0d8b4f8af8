// The Monte Carlo run as a library: which samples a run covers (the whole study, a shard, or an
// open-ended prefix for --until-halfwidth), the map from sample index to perturbation, and the run
// itself over threads and MPI ranks. Finished blocks reach a McRecordSink in sample order and the
// McSummary block by block, so what is stored and summarised never depends on threads, ranks or
// completion order. Under mpirun rank r runs blocks r, r + N, r + 2N, ...; each rank encodes its
// blocks with the sink, and rank 0 decodes the others' and stores every block in order. It knows no
// files and prints nothing: reports/files/run_folder.h is the sink of `perch mc`, cli/ the caller.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/batch.h"
#include "engine/core/status.h"
#include "engine/mc_summary.h"
#include "engine/study.h"

namespace perch {

class McRanks;

using SampleSource = std::function<Perturbation(std::uint64_t)>;

struct McOptions {
  int threads = 0;                       // 0: all cores
  double until_halfwidth = 0.0;          // > 0: add samples until every variant's Wilson half-width <= this
  std::uint64_t max_samples = 10000000;  // the cap for until_halfwidth
  std::uint64_t block_size = 1024;       // samples per block and per stored chunk
  const std::atomic<bool>* stop = nullptr;  // set (SIGINT): stop after the current block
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
// and the perturbation targets that vary; false with *error when the study defines neither.
bool MakeSampleSource(const Study& study, std::uint64_t sample_count, SampleSource* draw,
                      std::vector<PerturbationTarget>* columns, std::string* error);

// The study's explicit cases, in order, as the samples (a case's index is its sample index) and the
// targets any case sets; false with *error when the study has no cases.
bool MakeCaseSource(const Study& study, SampleSource* draw, std::vector<PerturbationTarget>* columns,
                    std::string* error);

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
  // The results back from those bytes; false with *error when they are malformed.
  virtual bool Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results,
                      std::uint64_t* samples, std::string* error) = 0;
  // Keeps a block (its bytes and its results, as above); blocks come in sample order. False with
  // *error (e.g. disk full) stops the run.
  virtual bool Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
                     std::span<const RunResult> results, std::string* error) = 0;
};

// Called on rank 0 after every stored block with one past the last sample stored.
using McProgress = std::function<void(std::uint64_t next_sample)>;

struct McRunReport {
  std::uint64_t done = 0;           // one past the last sample stored (absolute index)
  bool interrupted = false;         // stopped by options.stop
  bool stopped_by_halfwidth = false;
  bool failed = false;              // the sink refused a block (error says why); rank 0 only
  std::string error;
  double wall_seconds = 0.0;
  int threads = 0;
};

// Runs samples [start, range.end) (start > range.first when resuming) through every controller,
// adding each block to *summary and storing it in *sink on rank 0. `summary` may already hold the
// samples before `start`; when they reach until_halfwidth nothing is run.
McRunReport RunMonteCarlo(const Study& study, const McOptions& options, const McRange& range, std::uint64_t start,
                          const SampleSource& draw, McRecordSink* sink, McSummary* summary,
                          const McProgress& progress = {});

}  // namespace perch
