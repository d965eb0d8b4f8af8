// The defaults of a law without memory.
#include "controllers/controller.h"

#include <algorithm>
#include <stdexcept>

namespace perch {

const ControllerStates& Controller::States() const {
  static const ControllerStates none;
  return none;
}

ControlOutput Controller::ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                            const ControllerMemory& /*memory*/) const {
  return Compute(t_s, state, plan);
}

void Controller::InitialMemory(const State& /*measured*/, const Plan& /*plan*/, std::span<double> continuous,
                               std::span<double> discrete) const {
  std::fill(continuous.begin(), continuous.end(), 0.0);
  std::fill(discrete.begin(), discrete.end(), 0.0);
}

void Controller::MemoryDerivative(double /*t_s*/, const State& /*measured*/, const Plan& /*plan*/,
                                  const ControllerMemory& /*memory*/, std::span<double> derivative) const {
  if (!derivative.empty()) throw std::logic_error("a controller declares continuous states but no MemoryDerivative");
}

void Controller::AdvanceDiscrete(double /*t_s*/, const State& /*measured*/, const Plan& /*plan*/,
                                 const ControllerMemory& /*memory*/, std::span<double> next) const {
  if (!next.empty()) throw std::logic_error("a controller declares discrete states but no AdvanceDiscrete");
}

}  // namespace perch
