// `perch mc`: a study's Monte Carlo batch from samples to files. Draws each sample's perturbation
// (or takes the study's explicit cases), runs the batch, streams records.csv in checksummed chunks
// (reports/records_checkpoint.h), and writes summary.json (identical between runs of the same
// study, whatever the thread count, rank count, sharding or resumption), run_info.json (timing and
// machine) and the resolved study into the output folder. A shard (`--shard K/N`) writes shard.json
// instead of summary.json; `perch merge` (reports/mc_merge.h) joins shards. Under mpirun, rank r
// runs blocks r, r + N, r + 2N, ... and rank 0 writes every block in sample order.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/study.h"

namespace perch {

class McRanks;

struct McOptions {
  std::string out_dir;
  int threads = 0;
  bool quiet = false;
  double until_halfwidth = 0.0;     // > 0: add samples until every variant's Wilson half-width <= this
  std::uint64_t max_samples = 10000000;  // the cap for until_halfwidth
  std::uint64_t block_size = 1024;  // samples per block and per records chunk
  std::string engine_version;
  const std::atomic<bool>* stop = nullptr;
  bool resume = false;  // continue the run in out_dir from its last intact chunk (or start it)
  bool force = false;   // a non-empty out_dir: replace perch's result files in it
  int shard_index = 0;  // 1-based shard of `--shard K/N`; 0: the whole study
  int shard_count = 0;
  McRanks* ranks = nullptr;  // MPI ranks; null: this process alone
};

struct McResult {
  int exit_code = 0;
  std::uint64_t samples_done = 0;     // one past the last sample written (absolute index)
  std::uint64_t resumed_from = 0;     // first sample this invocation ran (0 unless resumed)
  bool interrupted = false;
  bool writer = true;                 // this process wrote the files (rank 0): it prints the summary
  std::string summary_text;
};

// The map from sample index to perturbation of the study (sampled design, or its cases in order)
// and the sample count it defines; false with *error when the study defines neither.
bool MakeSampleSource(const Study& study, std::uint64_t sample_count,
                      std::function<Perturbation(std::uint64_t)>* draw, std::vector<PerturbationTarget>* columns,
                      std::string* error);

// Samples [first, end) of shard `index` (1-based) of `count` over `samples` samples.
void ShardRange(std::uint64_t samples, int index, int count, std::uint64_t* first, std::uint64_t* end);

// The first difference between two resolved studies, as "KEY: A (before) vs B (now)"; empty when equal.
std::string DescribeStudyDifference(const std::string& before_yaml, const std::string& now_yaml);

McResult RunMonteCarlo(const Study& study, const McOptions& options);

}  // namespace perch
