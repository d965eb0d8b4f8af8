#include "engine/run.h"

namespace perch {

RunResult RunOne(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                 std::uint64_t run_index, Simulator* simulator, std::vector<TraceRow>* trace) {
  const ClosedLoop loop = MakeClosedLoop(study, controller_index, perturbation, run_index);
  RunResult result;
  std::string error;
  if (!loop.plant.IsValid(&error)) {
    // A dispersion that leaves no physical plant (e.g. negative mass) is an outcome, not a crash.
    result.outcome.kind = OutcomeKind::kSolverFailure;
    result.outcome.message = "dispersed plant is invalid: " + error;
  } else if (!loop.wind.IsValid(&error)) {
    result.outcome.kind = OutcomeKind::kSolverFailure;
    result.outcome.message = "sampled wind is invalid: " + error;
  } else {
    result.outcome = simulator->Run(loop, MakeInitialState(study, controller_index, perturbation), study.simulation.max_time_s, trace,
                                    study.simulation.trace_interval_s);
  }
  result.verdict = Judge(study.success, study.plan_options.target_z_m, result.outcome);
  return result;
}

}  // namespace perch
