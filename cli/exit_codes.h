// The one exit-code table of the perch tool (documented in README.md).
#pragma once

namespace perch {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitCheckFailed = 1,   // a check found a problem (the gate found a regression)
  kExitBadInput = 2,      // bad input or usage, CLI11's parse errors included
  kExitRuntimeFailure = 3,  // a run-time failure, e.g. I/O
  // Not an error: the run finished and every file is whole, but the stopping target it was given
  // was not met (perch mc --until-halfwidth stopped at --max-samples; summary.json says
  // "target_reached": false).
  kExitTargetNotReached = 4,
  kExitInterrupted = 130, // SIGINT (128 + 2): stopped after the current block, partial results marked
  kExitTerminated = 143,  // SIGTERM (128 + 15, what batch schedulers send at the time limit): as SIGINT
};

}  // namespace perch
