// The parallel batch runner: samples [first, first + count) of a study, each through every
// controller variant with the same perturbation (common random numbers), on all cores (oneTBB),
// one Simulator per worker thread reused across runs. Finished blocks are handed to a sink on the
// calling thread in sample-index order, so what the sink writes never depends on thread count,
// block size or completion order. A failed run is an outcome in its record; it never stops the batch.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/run.h"
#include "engine/run_control.h"
#include "engine/study/study.h"

namespace perch {

struct BatchOptions {
  std::uint64_t first_sample = 0;
  std::uint64_t sample_count = 0;
  // Threads, samples per block handed to the sink, the stop flag (the batch ends after the current
  // block) and the progress, updated after every block the sink took with one past its last sample.
  RunControl control;
  // The run index of sample i (RunOne's `run_index`, which selects a discrete flight computer's
  // sensor noise); null: i itself. A sweep numbers its runs by grid point (sweeps/grid.h).
  std::function<std::uint64_t(std::uint64_t)> run_index;
  // The controller entries sample i runs through (as many as the study's, in its order); null: the
  // study's. A sweep over a controller option builds them per grid point (sweeps/grid.h).
  std::function<const std::vector<ControllerSpec>&(std::uint64_t)> controllers;
};

enum class SinkVerdict { kContinue, kStop, kFailed };

class BatchSink {
 public:
  virtual ~BatchSink() = default;
  // perturbations[j] and results[j * variants + k] belong to sample first_index + j and variant k.
  virtual SinkVerdict ConsumeBlock(std::uint64_t first_index, std::span<const Perturbation> perturbations,
                                   std::span<const RunResult> results) = 0;
};

struct BatchReport {
  std::uint64_t samples_done = 0;  // contiguous from first_sample
  bool interrupted = false;        // stopped by options.control.stop
  bool stopped_by_sink = false;
  bool sink_failed = false;
  double wall_seconds = 0.0;
  int threads = 0;
};

// `draw(i)` gives sample i's perturbation; it must be a pure, thread-safe function of i.
BatchReport RunBatch(const Study& study, const std::function<Perturbation(std::uint64_t)>& draw,
                     const BatchOptions& options, BatchSink* sink);

}  // namespace perch
