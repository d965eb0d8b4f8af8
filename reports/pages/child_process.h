// Runs another program (the report's figure script) without a shell: its arguments are passed as
// they are, and what it prints comes back as a string, so that every file perch leaves is written
// by perch's own checked writer (reports/files/output_folder.h), never by a shell redirect that would
// follow a symlink planted in the output folder.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace perch {

struct ChildResult {
  int exit_status = -1;  // the program's exit status; 128 + N when signal N ended it
  std::string output;    // its stdout and stderr, interleaved as written
};

// Runs argv[0] (looked up on PATH when it has no slash) with argv, stdin from /dev/null, and waits.
// A Failure when the program cannot be started or waited for.
Status RunChild(const std::vector<std::string>& argv, ChildResult* result);

}  // namespace perch
