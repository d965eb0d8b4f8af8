#include "engine/run.h"

#include "engine/core/format.h"

namespace perch {
namespace {

// A plant that cannot hover is flown like any other (its end state is a real one), then recorded
// as cannot_hover with the constraint it violates and how the flight ended.
void MarkCannotHover(const std::string& constraint, Outcome* outcome) {
  std::string ending = ToString(outcome->kind) + " at t = " + FormatDouble(outcome->time_s) + " s";
  if (!outcome->message.empty()) ending += " (" + outcome->message + ")";
  outcome->kind = OutcomeKind::kCannotHover;
  outcome->message = "dispersed plant cannot hover: " + constraint + "; flown anyway: it ended in " + ending;
}

}  // namespace

RunResult RunOne(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                 std::uint64_t run_index, Simulator* simulator, std::vector<TraceRow>* trace) {
  return RunOne(study, study.controllers.at(controller_index), perturbation, run_index, simulator, trace);
}

RunResult RunOne(const Study& study, const ControllerSpec& controller, const Perturbation& perturbation,
                 std::uint64_t run_index, Simulator* simulator, std::vector<TraceRow>* trace) {
  const ClosedLoop loop = MakeClosedLoop(study, controller, perturbation, run_index);
  RunResult result;
  if (Status physical = loop.plant.IsPhysical("plant"); !physical.ok()) {
    // No physical plant (e.g. a negative mass): nothing to simulate, and no controller to blame.
    result.outcome.kind = OutcomeKind::kInvalidSample;
    result.outcome.message = "dispersed plant is not physical: " + physical.message;
  } else if (Status wind = loop.wind.IsValid(); !wind.ok()) {
    result.outcome.kind = OutcomeKind::kInvalidSample;
    result.outcome.message = "sampled wind is not physical: " + wind.message;
  } else {
    result.outcome = simulator->Run(loop, MakeInitialState(study, controller, perturbation),
                                    study.simulation.max_time_s, trace, study.simulation.trace_interval_s);
    if (Status hover = loop.plant.CanHover("plant"); !hover.ok()) MarkCannotHover(hover.message, &result.outcome);
  }
  result.verdict = Judge(study.success, study.plan_options.target_z_m, result.outcome);
  return result;
}

}  // namespace perch
