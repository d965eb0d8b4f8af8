#include "engine/run_memory.h"

#include <stdexcept>

namespace perch {

void RunMemory::Start(const ClosedLoop& loop, const State& initial) {
  static const ControllerStates none;
  const ControllerStates& states = loop.controller != nullptr ? loop.controller->States() : none;
  initial_continuous_.assign(states.continuous.size(), 0.0);
  discrete_.assign(states.discrete.size(), 0.0);
  next_discrete_.assign(states.discrete.size(), 0.0);
  active_ = !states.empty();
  if (loop.IsDiscrete() || states.empty()) return;
  if (!states.discrete.empty()) throw std::logic_error("a controller with discrete states on the continuous flight computer");
  loop.controller->InitialMemory(initial, *loop.plan, initial_continuous_, discrete_);
}

ControlOutput RunMemory::Tick(const ClosedLoop& loop, long long k, double t_k, const State& measured,
                              std::span<const double> continuous) {
  const Controller& law = *loop.controller;
  if (k == 0) {
    law.InitialMemory(measured, *loop.plan, initial_continuous_, discrete_);
    continuous = initial_continuous_;
  }
  const ControllerMemory memory{continuous, discrete_};
  const ControlOutput control = law.ComputeWithMemory(t_k, measured, *loop.plan, memory);
  if (!discrete_.empty()) {
    law.AdvanceDiscrete(t_k, measured, *loop.plan, memory, next_discrete_);
    discrete_.swap(next_discrete_);
  }
  measured_ = measured;
  return control;
}

std::vector<double> RunMemory::Values(std::span<const double> continuous) const {
  std::vector<double> values(continuous.begin(), continuous.end());
  values.insert(values.end(), discrete_.begin(), discrete_.end());
  return values;
}

}  // namespace perch
