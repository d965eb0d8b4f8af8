// Reading a study from YAML: the strict loader behind every subcommand (unknown keys, bad types and
// out-of-range values are errors naming file, line, key and value) and the command-line overrides.
#pragma once

#include <cstdint>
#include <string>

#include "engine/study.h"

namespace perch {

// Command-line values that replace the study file's (and appear in its resolved form).
struct StudyOverrides {
  std::int64_t samples = -1;  // monte_carlo.samples; -1: keep
  std::int64_t seed = -1;     // monte_carlo.seed; -1: keep
};

// Load and validate. On failure returns false with *error = "FILE:LINE: message" and leaves
// *study untouched.
bool LoadStudyFromFile(const std::string& path, Study* study, std::string* error,
                       const StudyOverrides& overrides = {});
bool LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                       std::string* error, const StudyOverrides& overrides = {});

}  // namespace perch
