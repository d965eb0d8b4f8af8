// How one closed-loop run ended (Outcome): the kind, the time and state there, the integrator's
// counters and a message. Written by the simulator (engine/simulator.h) and by RunOne
// (engine/run.h); read by the success criteria, the contact quantities and every writer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/core/model.h"

namespace perch {

enum class OutcomeKind {
  kContact,        // the pad reached the wall plane
  kGroundStrike,   // z fell below the floor, or started below it (at t = 0)
  kTimeout,        // neither by max_time_s
  kTooManySteps,   // the solver's step limit was reached
  kNonFinite,      // the state or the command became NaN or infinite
  kSolverFailure,  // CVODE failed (its own message is kept)
  kWallClockLimit, // simulation.max_wall_seconds passed: depends on the machine, NOT reproducible
  // Set by RunOne, not by Simulator::Run:
  kInvalidSample,  // the sample's dispersed plant or wind is not physical (VehicleParams::IsPhysical,
                   // Wind::IsValid): not simulated, no state, left out of every success rate
  kCannotHover,    // a physical plant that cannot hover (VehicleParams::CanHover): flown to its end
                   // (the message says how it ended) and counted as a failure
  kNotRun,         // no simulation has written this outcome yet: the default of a new Outcome.
                   // Every path of Simulator::Run and RunOne sets a kind, so no record holds it.
};
inline constexpr EnumName<OutcomeKind> kOutcomeKindNames[] = {
    {OutcomeKind::kContact, "contact"},
    {OutcomeKind::kGroundStrike, "ground_strike"},
    {OutcomeKind::kTimeout, "timeout"},
    {OutcomeKind::kTooManySteps, "too_many_steps"},
    {OutcomeKind::kNonFinite, "non_finite"},
    {OutcomeKind::kSolverFailure, "solver_failure"},
    {OutcomeKind::kWallClockLimit, "wall_clock_limit"},
    {OutcomeKind::kInvalidSample, "invalid_sample"},
    {OutcomeKind::kCannotHover, "cannot_hover"},
    {OutcomeKind::kNotRun, "not_run"}};
constexpr std::span<const EnumName<OutcomeKind>> NamesOf(OutcomeKind) { return kOutcomeKindNames; }

struct Outcome {
  // Not a failure until a run says so: a default-constructed Outcome (a slot of a batch's result
  // block, a test's hand-made contact) is one that nothing has simulated.
  OutcomeKind kind = OutcomeKind::kNotRun;
  double time_s = 0.0;  // of contact, strike or stop (0 for an invalid_sample: nothing was simulated)
  State state{};        // at that time (zeros for an invalid_sample, which records.csv leaves empty)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::string message;  // empty on contact
  // A law with memory (controllers/controller.h): its continuous, then its discrete states at that
  // time, named by Controller::States(); empty for a law without memory.
  std::vector<double> controller_state;
};

}  // namespace perch
