// run_info.json: how a run went on this machine (timing, threads, ranks, resume, peak memory), kept
// apart from the results so that they stay byte-identical between runs. One struct and one writer
// for every command that writes it (perch mc, sweep, ablate, merge) and for the Python module's
// run_mc, so every run_info.json has the same keys (README, "run_info.json").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "reports/files/output_folder.h"

namespace perch {

struct RunInfo {
  std::string command;                 // "perch mc", "perch sweep", "perch ablate", "perch merge", "perch.run_mc"
  double wall_seconds = 0.0;           // the run itself (perch merge: the merge)
  int threads = 0;                     // worker threads (perch merge: 1)
  int ranks = 1;                       // MPI ranks (perch mc under mpirun)
  std::uint64_t samples = 0;           // samples the results hold (each through every variant)
  std::uint64_t samples_run_now = 0;   // of them, those this invocation ran (a resume: the rest; merge: 0)
  std::uint64_t variants = 0;          // controller variants each sample ran through
  std::optional<std::uint64_t> resumed_from_sample;  // --resume: the first sample run now
  std::uint64_t torn_bytes_dropped = 0;              // --resume: a torn records chunk cut off
  bool interrupted = false;            // stopped by SIGINT/SIGTERM (Ctrl-C); the results are marked incomplete
  std::vector<std::string> merged_from;              // perch merge: the shard folders, in order
  std::optional<double> sensitivity_seed_wall_seconds;  // perch sweep --adaptive with a seed (in wall_seconds)
  std::uint64_t max_rss_bytes = 0;     // getrusage's peak resident memory of max_rss_of
  std::string max_rss_of = "this process";

  // Every key, always, in this order; a key that does not apply is null (or empty).
  nlohmann::json ToJson() const;
};

// The peak resident memory of this process so far (getrusage's ru_maxrss), in bytes.
std::uint64_t MaxResidentBytes();

// run_info.json in `folder` (two-space JSON and a newline); a failure to write is a Status failure.
Status WriteRunInfo(OutputFolder& folder, const RunInfo& info);

}  // namespace perch
