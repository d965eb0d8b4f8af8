// The one interface every controller variant implements: (time, state, plan) -> thrust and pitch
// moment, and for a law with memory (an integrator, a filter, an observer) the states it keeps.
// Gains live in the variant's options, fixed at construction. The memory of a run lives in the run
// (the simulator's vectors, engine/simulator.h), never in the instance: every method is const and
// one instance is shared by every worker thread, so a record never depends on the thread that ran
// it. A law without memory overrides Compute alone.
//
// A law with memory declares its states (States) and overrides the four memory methods:
//   * continuous states x_c are integrated with the plant by the closed loop's integrator:
//     dx_c/dt = MemoryDerivative(t, measured state, x_c, x_d). The command and the derivative read
//     them at every right-hand side evaluation, so they join CVODE's error test and Jacobian.
//   * discrete states x_d advance at a discrete flight computer's ticks, in the canonical form of a
//     sampled controller: at tick k the command is ComputeWithMemory(t_k, y_k, x_k), then
//     x_{k+1} = AdvanceDiscrete(t_k, y_k, x_k). They hold between ticks like the command. A study
//     refuses a law with discrete states on the continuous flight computer (no ticks to advance at).
//   * InitialMemory(y_0) gives both at t = 0 from the first measured state (the initial state, or
//     tick 0's measurement on a discrete flight computer) and the plan.
// On a discrete flight computer, MemoryDerivative sees the last tick's measurement (held, like the
// command). docs/controllers.md ("Controllers with state") has the contract with an example.
// Everything crosses the interface as plain numbers in caller-owned arrays: what a plugin's ABI, a
// Python law (numpy views of the same arrays) and a batch form over SIMD lanes all carry.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "engine/core/model.h"
#include "engine/core/plan.h"

namespace perch {

struct ThrustMoment {
  double thrust_N = 0.0;   // along the body thrust axis b3
  double moment_Nm = 0.0;  // about body y, positive nose-up
};

struct ControlOutput {
  ThrustMoment command;
  ReferencePoint reference;        // the reference point the law used (by time or by position)
  double pitch_command_rad = 0.0;  // the attitude the moment law tracked
};

// The names of a law's states, each ending in its unit (`disturbance_x_N`): the optional columns of
// records.csv and of trace CSVs (`controller_<name>`).
struct ControllerStates {
  std::vector<std::string> continuous;
  std::vector<std::string> discrete;

  std::size_t size() const { return continuous.size() + discrete.size(); }
  bool empty() const { return size() == 0; }
};

// A run's memory as the law reads it: its continuous states, then its discrete ones.
struct ControllerMemory {
  std::span<const double> continuous;
  std::span<const double> discrete;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // `plan` is the nominal plan of the study; the controller decides how to index it. For a law with
  // memory: the command with every state at zero.
  virtual ControlOutput Compute(double t_s, const State& state, const Plan& plan) const = 0;

  // The law's states; none unless a law declares some.
  virtual const ControllerStates& States() const;
  // The command with the run's memory. Default: Compute (a law without memory).
  virtual ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                          const ControllerMemory& memory) const;
  // Both parts of the memory at t = 0 (spans sized as States() says). Default: zeros.
  virtual void InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                             std::span<double> discrete) const;
  // d(continuous)/dt. Default: none (a law without continuous states is never asked).
  virtual void MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                                std::span<double> derivative) const;
  // The discrete states after tick t_s, written to `next` (never aliasing memory.discrete).
  virtual void AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                               std::span<double> next) const;

  // The largest relative tolerance at which this law's runs meet perch's accuracy target (1e-4 m/s
  // in the contact speed, docs/performance.md): the simulator integrates them at the smaller of
  // this and the study's. 0 (the default): the study's.
  virtual double RelativeToleranceCap() const { return 0.0; }
};

}  // namespace perch
