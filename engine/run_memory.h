// One run's controller memory (controllers/controller.h) beside the integrator's vector, which
// carries the continuous states: the continuous states' start, the discrete states (advanced at a
// discrete flight computer's ticks) and the last tick's measurement (what the continuous states'
// derivative reads between ticks). The simulator (engine/simulator.cc) keeps one per worker and
// reuses it, so a run allocates nothing here after the first of its length. SUNDIALS-free.
#pragma once

#include <span>
#include <vector>

#include "controllers/controller.h"
#include "engine/closed_loop.h"
#include "engine/core/model.h"

namespace perch {

class RunMemory {
 public:
  // Sized for the loop's controller (zeros; empty for a law without memory, so nothing of the run
  // before is left); on a continuous loop also the memory at t = 0 from the
  // initial state (a discrete loop starts it at tick 0). A law with discrete states on the
  // continuous computer is a programmer error here: the study refuses it at load.
  void Start(const ClosedLoop& loop, const State& initial);

  // Tick k of a discrete loop at t_k with the tick's measurement and the continuous states there
  // (ignored at tick 0, which starts them): the command from x_k, then x_{k+1}.
  ControlOutput Tick(const ClosedLoop& loop, long long k, double t_k, const State& measured,
                     std::span<const double> continuous);

  // The law keeps states (as Start found): the run has memory to carry and report.
  bool active() const { return active_; }
  std::span<const double> initial_continuous() const { return initial_continuous_; }
  std::span<const double> discrete() const { return discrete_; }
  // What the controller reads besides y: on a discrete loop whose first tick ran, the held tick.
  HeldTick Held(bool ticked) const { return {ticked ? &measured_ : nullptr, discrete_}; }
  // Continuous states, then discrete ones: Outcome::controller_state and TraceRow's.
  std::vector<double> Values(std::span<const double> continuous) const;

 private:
  std::vector<double> initial_continuous_, discrete_, next_discrete_;
  State measured_{};
  bool active_ = false;
};

}  // namespace perch
