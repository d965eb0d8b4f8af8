// The integrators of the closed loop (engine/closed_loop.h): SUNDIALS CVODES, or ARKODE's ERKStep
// for a discrete flight computer's loop (SolverOptions::discrete_integrator, in
// engine/simulation_options.h), with wall contact and ground strike located by the integrator's
// root finding, ending in an Outcome (engine/outcome.h). This header is SUNDIALS-free;
// engine/simulator.cc includes CVODES and ARKODE for the closed loop (engine/fixed_vector.{h,cc},
// its N_Vector, see SUNDIALS' vector header only) and engine/core/ode_integration.cc CVODES for the
// auxiliary ODEs; no other file does. A Simulator is one worker's integrator: it owns its SUNContext
// and its CVODE and ERKStep memories and reuses them across runs (CVodeReInit, ERKStepReInit). Not
// thread-safe; use one per thread.
#pragma once

#include <memory>
#include <vector>

#include "controllers/controller.h"
#include "engine/closed_loop.h"
#include "engine/core/model.h"
#include "engine/outcome.h"
#include "engine/simulation_options.h"

namespace perch {

// One row of a time series: state, the reference and command the controller produced.
struct TraceRow {
  double time_s = 0.0;
  State state{};
  ControlOutput control;
  RotorSpeeds rotor_command_radps{};
  std::vector<double> controller_state;  // a law with memory: continuous, then discrete (Outcome's order)
};

class Simulator {
 public:
  explicit Simulator(const SolverOptions& options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Integrates from t = 0 until contact, strike, max_time_s or failure. With `trace`, also records
  // rows every trace_interval_s and at the final time. A discrete loop stops at every tick (and,
  // with a pose delay, at every pose sample), where the held command jumps, and crosses it as
  // SolverOptions::tick_crossing says.
  Outcome Run(const ClosedLoop& loop, const State& initial, double max_time_s,
              std::vector<TraceRow>* trace = nullptr, double trace_interval_s = 0.001);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace perch
