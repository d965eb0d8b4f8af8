// Reading a study from YAML: the strict loader behind every subcommand (unknown keys, bad types and
// out-of-range values are errors naming file, line, key and value) and the command-line overrides.
// The format it reads is described in engine/study/study_format.h; studies derived from a loaded one
// are engine/study/derived_study.h's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// Command-line values that replace the study file's (and appear in its resolved form).
struct StudyOverrides {
  std::int64_t samples = -1;  // monte_carlo.samples; -1: keep
  std::optional<std::uint64_t> seed;  // monte_carlo.seed, 0 ... 2^64 - 1; none: keep
  // "KEY=VALUE" each (`--set`, engine/study/set_overrides.h), applied in order to the study's
  // resolved form, which is then read again: a refusal names the argument; a rule that the new
  // value breaks elsewhere names the line of the resolved form (`perch validate` prints it).
  std::vector<std::string> set;
};

// Load and validate. On failure the message reads "FILE:LINE: message" and *study is untouched:
// kBadInput for a study (or a file it names) that cannot be read or breaks a rule, kFailure for an
// I/O error while reading it.
Status LoadStudyFromFile(const std::string& path, Study* study, const StudyOverrides& overrides = {});
Status LoadStudyFromText(const std::string& yaml_text, const std::string& source_name, Study* study,
                         const StudyOverrides& overrides = {});

}  // namespace perch
