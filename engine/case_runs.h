// A study's explicit cases run through every controller: the cases as the samples of the batch
// runner (MakeCaseSource: a case's index is its sample and run index, as perch mc runs a study
// without perturbations), collected in case-major order for the case table (reports/forms/case_report.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/run.h"
#include "engine/study/study.h"

namespace perch {

struct CaseResult {
  std::string case_name;
  std::string controller_name;
  RunResult run;
};

// What RunCases keeps per case and controller at most (the CaseResult with its names and the run's
// message), which perch cases checks against the machine's memory before it runs (issue 25 item 4).
inline constexpr std::uint64_t kCaseResultBytes = 512;

// Every case through every controller, in that order (case-major); empty when the study has no
// cases. `threads`: 0 for all cores; the results do not depend on it.
std::vector<CaseResult> RunCases(const Study& study, int threads = 0);

}  // namespace perch
