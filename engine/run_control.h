// How a caller drives a long run: the threads and block size it runs with, the flag that stops it
// after the current block, and where it says how far it is. Every runner's options embed one
// RunControl (Monte Carlo, batch, sweep, grid, ablation, tuner, gate, rare events, sensitivity
// analysis), so a caller sets these four once, the same way for every command.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "engine/core/status.h"

namespace perch {

// The most worker threads a run accepts: the CLI's --threads and the Python module's threads= are
// both checked against it (CheckRunControl), so that an absurd count is refused with a message
// instead of exhausting the machine inside TBB (issue 25 item 6: threads=100000 crashed).
inline constexpr int kMaxThreads = 1024;

// Where a long run says how far it is, always on the calling thread (cli/progress.h draws it on
// stderr; the Python module calls back into Python). A run calls Start once per stretch it counts,
// Update as blocks finish and Finish at the end of the stretch.
class ProgressReporter {
 public:
  virtual ~ProgressReporter() = default;
  virtual void Start(const std::string& label, std::uint64_t total) = 0;
  virtual void Update(std::uint64_t done) = 0;
  virtual void Finish(std::uint64_t done) = 0;
  // What is counted, when it is not samples (perch tune counts evaluations), and a short text
  // shown after the counts until replaced (the tuner's best value so far); empty: none.
  virtual void SetUnit(const std::string& /*unit*/) {}
  virtual void SetDetail(const std::string& /*detail*/) {}
};

struct RunControl {
  int threads = 0;                          // 0: all cores; the results never depend on it
  std::uint64_t block_size = 1024;          // samples per block; the results never depend on it
  const std::atomic<bool>* stop = nullptr;  // raised (SIGINT, SIGTERM): stop after the current block
  ProgressReporter* progress = nullptr;     // null: say nothing

  bool stopped() const { return stop != nullptr && stop->load(); }
};

// Bad input unless 0 <= control.threads <= kMaxThreads; the entry points that take a RunControl
// from outside (RunMonteCarloStudy, the Python module) call it before anything runs.
inline Status CheckRunControl(const RunControl& control) {
  if (control.threads < 0 || control.threads > kMaxThreads) {
    return Status::BadInput("threads = " + std::to_string(control.threads) + ". Violated constraint: 0 <= threads <= " +
                            std::to_string(kMaxThreads) + " (0: all cores)");
  }
  return Status::Ok();
}

}  // namespace perch
