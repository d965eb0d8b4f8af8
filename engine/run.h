// One run of a study: a controller variant under a perturbation, simulated and judged.
#pragma once

#include <vector>

#include "engine/simulator.h"
#include "engine/study/study.h"
#include "engine/success.h"

namespace perch {

struct RunResult {
  Outcome outcome;
  Verdict verdict;
};

// `run_index`: the sample index of a Monte Carlo run, the case index of a case (MakeClosedLoop).
RunResult RunOne(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                 std::uint64_t run_index, Simulator* simulator, std::vector<TraceRow>* trace = nullptr);
// The same with the controller entry given instead of the study's (MakeClosedLoop).
RunResult RunOne(const Study& study, const ControllerSpec& controller, const Perturbation& perturbation,
                 std::uint64_t run_index, Simulator* simulator, std::vector<TraceRow>* trace = nullptr);

}  // namespace perch
