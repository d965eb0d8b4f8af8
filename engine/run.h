// One run of a study: a controller variant under a perturbation, simulated and judged.
#pragma once

#include <vector>

#include "engine/simulator.h"
#include "engine/study.h"
#include "engine/success.h"

namespace perch {

struct RunResult {
  Outcome outcome;
  Verdict verdict;
};

RunResult RunOne(const Study& study, std::size_t controller_index, const Perturbation& perturbation,
                 Simulator* simulator, std::vector<TraceRow>* trace = nullptr);

}  // namespace perch
