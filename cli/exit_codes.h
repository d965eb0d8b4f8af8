// The one exit-code table of the perch tool (documented in README.md).
#pragma once

namespace perch {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitCheckFailed = 1,   // a check found a problem (the gate found a regression)
  kExitBadInput = 2,      // bad input or usage, CLI11's parse errors included
  kExitRuntimeFailure = 3,  // a run-time failure, e.g. I/O
  kExitInterrupted = 130, // SIGINT
};

}  // namespace perch
