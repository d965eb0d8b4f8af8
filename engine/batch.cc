#include "engine/batch.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace perch {

BatchReport RunBatch(const Study& study, const std::function<Perturbation(std::uint64_t)>& draw,
                     const BatchOptions& options, BatchSink* sink) {
  const auto started = std::chrono::steady_clock::now();
  BatchReport report;
  report.threads = options.control.threads > 0 ? options.control.threads : tbb::info::default_concurrency();
  const std::size_t variants = study.controllers.size();
  const std::uint64_t block = std::max<std::uint64_t>(1, options.control.block_size);

  tbb::task_arena arena(report.threads);
  tbb::enumerable_thread_specific<std::unique_ptr<Simulator>> simulators(
      [&] { return std::make_unique<Simulator>(study.simulation.solver); });
  std::vector<Perturbation> perturbations;
  std::vector<RunResult> results;

  for (std::uint64_t begin = 0; begin < options.sample_count; begin += block) {
    if (options.control.stopped()) {
      report.interrupted = true;
      break;
    }
    const std::uint64_t end = std::min(options.sample_count, begin + block);
    const std::uint64_t n = end - begin;
    perturbations.assign(n, Perturbation{});
    results.assign(n * variants, RunResult{});
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, n), [&](const tbb::blocked_range<std::uint64_t>& r) {
        Simulator& simulator = *simulators.local();
        for (std::uint64_t j = r.begin(); j != r.end(); ++j) {
          const std::uint64_t index = options.first_sample + begin + j;
          perturbations[j] = draw(index);
          const std::uint64_t run_index = options.run_index ? options.run_index(index) : index;
          const std::vector<ControllerSpec>& controllers =
              options.controllers ? options.controllers(index) : study.controllers;
          for (std::size_t k = 0; k < variants; ++k) {
            results[j * variants + k] = RunOne(study, controllers.at(k), perturbations[j], run_index, &simulator);
          }
        }
      });
    });
    const SinkVerdict verdict = sink->ConsumeBlock(options.first_sample + begin, perturbations, results);
    report.samples_done = end;
    if (verdict == SinkVerdict::kFailed) {
      report.sink_failed = true;
      break;
    }
    if (options.control.progress != nullptr) options.control.progress->Update(options.first_sample + end);
    if (verdict == SinkVerdict::kStop) {
      report.stopped_by_sink = true;
      break;
    }
  }
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

}  // namespace perch
