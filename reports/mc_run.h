// `perch mc`: a study's Monte Carlo batch from samples to files. Draws each sample's perturbation
// (or takes the study's explicit cases), runs the batch, streams records.csv, and writes
// summary.json (identical between runs of the same study), run_info.json (timing and machine) and
// the resolved study into the output folder.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/study.h"

namespace perch {

struct McOptions {
  std::string out_dir;
  int threads = 0;
  bool quiet = false;
  double until_halfwidth = 0.0;     // > 0: add samples until every variant's Wilson half-width <= this
  std::uint64_t max_samples = 10000000;  // the cap for until_halfwidth
  std::uint64_t block_size = 1024;
  std::string engine_version;
  const std::atomic<bool>* stop = nullptr;
};

struct McResult {
  int exit_code = 0;
  std::uint64_t samples_done = 0;
  bool interrupted = false;
  std::string summary_text;
};

// The map from sample index to perturbation of the study (sampled design, or its cases in order)
// and the sample count it defines; false with *error when the study defines neither.
bool MakeSampleSource(const Study& study, std::uint64_t sample_count,
                      std::function<Perturbation(std::uint64_t)>* draw, std::vector<PerturbationTarget>* columns,
                      std::string* error);

McResult RunMonteCarlo(const Study& study, const McOptions& options);

}  // namespace perch
