// A controller written in Python (a subclass of perch.Controller, python/perch/__init__.py) as
// perch's Controller: each call takes the GIL, hands the law numpy copies of the state and memory
// and a view of the plan, and checks what comes back. A law that raises, returns a non-finite
// number or the wrong shape makes that run's command NaN (it ends non_finite) and keeps the first
// such error, which the caller raises once the run is over (nothing of it is returned).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>
#include <string>

#include <pybind11/pybind11.h>

#include "controllers/controller.h"
#include "engine/study/study.h"

namespace perch {

// What both kinds of law from Python share: a name, the states, and the first error any call met
// ("controller NAME (KIND): ..."), which the caller raises once the run is over.
class ForeignLaw : public Controller {
 public:
  // The command with every state at zero (the interface's contract for a law with memory).
  ControlOutput Compute(double t_s, const State& state, const Plan& plan) const override {
    return ComputeWithMemory(t_s, state, plan, {});
  }
  const ControllerStates& States() const override { return states_; }
  std::string error() const;

 protected:
  ForeignLaw(std::string name, const char* kind) : name_(std::move(name)), kind_(kind) {}
  // Keeps `message` when it is the first error.
  void Fail(const std::string& message) const;

  std::string name_;
  ControllerStates states_;

 private:
  const char* kind_;  // "Python" or "compiled"
  mutable std::mutex error_mutex_;
  mutable std::string error_;
};

class PythonLaw : public ForeignLaw {
 public:
  // Reads the law's state_names and whether they advance continuously (derivative) or at ticks
  // (update); a law that cannot be one throws std::invalid_argument naming it.
  PythonLaw(pybind11::object law, std::string name);
  ~PythonLaw() override;

  ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                  const ControllerMemory& memory) const override;
  void InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                     std::span<double> discrete) const override;
  void MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                        std::span<double> derivative) const override;
  void AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                       std::span<double> next) const override;

  // Where a Ctrl-C inside the law stops the run (run_mc's flag); and whether one was met.
  void StopOn(std::atomic<bool>* stop) const { stop_ = stop; }
  bool interrupted() const { return interrupted_; }

 private:
  // Calls `method` (with the GIL held); on any error records it and returns a null object.
  pybind11::object Call(const char* method, pybind11::tuple arguments) const;
  // `values` as exactly out.size() finite doubles into `out`, or the error recorded (and NaN written).
  bool Numbers(const char* method, const pybind11::object& values, std::span<double> out) const;

  pybind11::object law_;
  mutable std::atomic<bool>* stop_ = nullptr;
  mutable std::atomic<bool> interrupted_{false};
};

// A law compiled with numba (perch.CompiledController, a @numba.cfunc of perch.LAW_SIGNATURE per
// method): called through its C function pointers, without the interpreter or the GIL, on any
// thread. Each function is f(t, state[10], reference by time[12], reference at the measured x[12],
// memory, out): compute writes (thrust_N, moment_Nm), derivative d(memory)/dt, update the memory
// after the tick, initial_state the memory at t = 0 (t = 0, memory zeros). A non-finite output is
// the law's error, kept as a Python law's is.
using CompiledFunction = void (*)(double t_s, const double* state, const double* reference_by_time,
                                  const double* reference_by_position, const double* memory, double* out);

class CompiledLaw : public ForeignLaw {
 public:
  struct Functions {
    CompiledFunction compute = nullptr, derivative = nullptr, update = nullptr, initial_state = nullptr;
  };
  CompiledLaw(Functions functions, std::vector<std::string> state_names, std::string name);

  ControlOutput ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                  const ControllerMemory& memory) const override;
  void InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                     std::span<double> discrete) const override;
  void MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                        std::span<double> derivative) const override;
  void AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                       std::span<double> next) const override;

 private:
  // Calls `function` with the plan at t (`by_time`, which the caller may have looked up already)
  // and at the measured x, and checks that its `out` is finite (else NaN, and the error kept).
  void Call(const char* method, CompiledFunction function, double t_s, const State& state, const Plan& plan,
            const ReferencePoint& by_time, const ControllerMemory& memory, std::span<double> out) const;

  Functions functions_;
};

// The study with `laws` ((name, perch.Controller) pairs) appended to its controllers, each on the
// study's flight computer with the default mixer. std::invalid_argument for a name a controller
// already has, or a law that is none (discrete states on the continuous flight computer).
// *made receives each law, to ask for its error() after the run (a perch.CompiledController joins
// as a CompiledLaw), and the Python ones apart, for the stop flag and Ctrl-C.
struct MadeLaws {
  std::vector<const ForeignLaw*> all;
  std::vector<const PythonLaw*> python;
};
Study StudyWithPythonLaws(const Study& study, const pybind11::list& laws, MadeLaws* made);

// The first error of any of `laws`, empty if none; whether a Ctrl-C was met inside any.
std::string FirstLawError(const MadeLaws& laws);
bool AnyLawInterrupted(const MadeLaws& laws);

// The module's classes the laws see: perch._perch.Plan (at_time, at_position, time_at_position)
// and perch._perch.ReferencePoint.
void BindPlanView(pybind11::module_& m);

}  // namespace perch
