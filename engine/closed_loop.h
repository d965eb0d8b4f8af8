// The closed loop of one run, apart from any integrator: the plant of engine/core/model.h, the
// controller and the mixer, the wind, the wall and the floor (ClosedLoop), with its state layout,
// the command it applies, its derivative, its Jacobian and that Jacobian's sparsity pattern, and
// the rotor speeds a run starts from. The simulator (engine/simulator.h) integrates it; the
// sensitivities (engine/sensitivity.h) differentiate it; the study (engine/study/study.h) builds it.
// A controller's continuous states extend the vector (ClosedLoopStateLayout). SUNDIALS-free: the
// Jacobian is a plain row-major array.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "controllers/controller.h"
#include "controllers/mixer.h"
#include "engine/core/flight_computer.h"
#include "engine/core/model.h"
#include "engine/core/plan.h"
#include "engine/core/vehicle.h"
#include "engine/core/wind.h"
#include "engine/simulation_options.h"

namespace perch {

// Where each part of the closed loop's state sits in the vector the integrators carry: the plant's
// states (engine/core/model.h, StateIndex) first, then the controller's continuous states
// (controllers/controller.h), which the integrator carries with the plant. A law without memory
// adds none, so the vector is the plant's alone. (A controller's discrete states, updated at a
// flight computer's ticks, are not integrated: they live beside the command a tick holds.)
struct ClosedLoopStateLayout {
  std::size_t plant_size = kStateSize;
  std::size_t controller_size = 0;  // the controller's continuous states

  constexpr std::size_t plant_offset() const { return 0; }
  constexpr std::size_t controller_offset() const { return plant_size; }
  constexpr std::size_t size() const { return plant_size + controller_size; }
};

// Everything one run needs. The plant may be a dispersed copy of the vehicle; the controller and
// the mixer use the nominal one, as a real flight controller would.
struct ClosedLoop {
  const Plan* plan = nullptr;
  const Controller* controller = nullptr;
  MixerKind mixer = MixerKind::kPerRotorClip;  // the controller entry's `mixer:`
  VehicleParams nominal;
  VehicleParams plant;
  Wind wind;  // the air the plant flies through (acts through plant.drag_coefficient_Nspm)
  // Null or continuous: the controller sees the true state at every instant. Discrete: ticks, hold,
  // delay and noise (engine/core/flight_computer.h), the noise drawn for (noise_seed, noise_index).
  const FlightComputer* flight_computer = nullptr;
  std::uint64_t noise_seed = 0;
  std::uint64_t noise_index = 0;  // the sample (or case) index: same noise for every controller
  double wall_x_m = 0.0;
  double mechanism_offset_m = 0.0;
  double floor_z_m = -1.0;

  bool IsDiscrete() const { return flight_computer != nullptr && flight_computer->IsDiscrete(); }
  // Where each part of this loop's state sits.
  ClosedLoopStateLayout StateLayout() const {
    return {kStateSize, controller != nullptr ? controller->States().continuous.size() : 0};
  }
  // The controller keeps states (continuous, discrete or both).
  bool HasMemory() const { return controller != nullptr && !controller->States().empty(); }
};

// The controller's inputs besides the vector y on a discrete loop: the last tick's measurement
// and discrete states, held until the next tick. Null `measured`: a continuous loop (the controller
// sees y's plant part).
struct HeldTick {
  const State* measured = nullptr;
  std::span<const double> discrete;
};

// The command a continuous closed loop applies at (t, state): controller, then mixer (nominal
// vehicle). A discrete one holds the command of its last tick instead (Simulator::Run).
// `memory`: the controller's (none for a law without memory).
RotorSpeeds ClosedLoopCommand(const ClosedLoop& loop, double t_s, const State& state, ControlOutput* control,
                              const ControllerMemory& memory = {});

// The rotor speeds at t = 0 for the chosen start (same for every sample of a study's controller):
// kPlan goes through the controller's own mixer.
RotorSpeeds InitialRotorSpeeds(MixerKind mixer, const VehicleParams& nominal, const Plan& plan, InitialRotors rotors);

// d(state)/dt of the continuous closed loop (ClosedLoopCommand, then StateDerivative on the plant
// in the loop's wind).
void ClosedLoopDerivative(const ClosedLoop& loop, double t_s, const State& state, State* derivative);
// The same for the whole vector y of StateLayout() (plant, then the controller's continuous states,
// whose derivative is the controller's MemoryDerivative). `hold`: a discrete loop's held tick.
void ClosedLoopDerivative(const ClosedLoop& loop, double t_s, std::span<const double> y, std::span<double> dy,
                          const RotorSpeeds* held_command = nullptr, const HeldTick& hold = {});

// The closed loop's Jacobian d(derivative)/d(state), row-major: jacobian[row][column]. Entries
// outside ClosedLoopJacobianPattern are exactly zero. At the kinks of the motor limits and of the
// mixer's saturation (DifferentiateMix) the one-sided derivative of the branch taken is used. For a
// discrete loop the held command does not depend on the state: the controller's rows are left out.
using StateMatrix = std::array<std::array<double, kStateSize>, kStateSize>;
void ClosedLoopJacobian(const ClosedLoop& loop, double t_s, const State& state, StateMatrix* jacobian);
// The structural non-zeros (the diagonal included, which CVODE's I - gamma J needs).
bool ClosedLoopJacobianPattern(std::size_t row, std::size_t column);
// For the whole vector of a loop with controller states, row-major n x n (n = layout.size()): the
// plant rows as above with the command read at the run's memory, and the controller's block (the
// rotor rows' columns of the controller's states; the controller's rows) by central differences,
// which tests/engine/closed_loop_test.cc checks against differences of ClosedLoopDerivative.
void ClosedLoopJacobian(const ClosedLoop& loop, double t_s, std::span<const double> y, const HeldTick& hold,
                        std::span<double> jacobian);
// The step of the closed loop's central differences at `value`: cbrt(DBL_EPSILON) max(1, |value|).
double DifferenceStep(double value);
// Its pattern: the controller's rows are full, and the rotor rows gain the controller's columns.
bool ClosedLoopJacobianPattern(const ClosedLoopStateLayout& layout, std::size_t row, std::size_t column);

}  // namespace perch
