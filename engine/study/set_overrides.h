// `--set KEY=VALUE` (the CLI, repeatable) and `set=` (Python's load_study): a value of the study
// replaced by one from the command line. KEY is the dotted path of the resolved study
// (monte_carlo.samples, plan.time_scale); a list's entry is named by its `name`, not its index
// (controllers.Mod.position_gain_Npm, cases.nominal.u0_mps; a list without names, such as
// sweep.axes, is replaced whole: sweep.axes=[...]). VALUE is YAML
// (9.1, true, fixed, "!Uniform {min: -0.2, max: 0.2}"). The study reader applies the arguments to
// the study's resolved form and reads that again (engine/study/study_reader.cc), so an override is
// checked exactly as the file is, is recorded in study.resolved.yaml, and a refusal names the
// argument where it would name a line.
#pragma once

#include <string>
#include <vector>

#include "engine/core/config_reader.h"

namespace perch {

// Applies each "KEY=VALUE" of `arguments` to `document` in order (a later one wins), recording where
// each value came from in *origins. Throws ConfigError naming the argument for a malformed one (no
// '=', an empty key or a YAML error in VALUE), a list entry no entry is named after (listing the
// names), or a path through a value that is not a map. A key the study does not know is left to
// the reader, which refuses it listing the keys that exist.
void ApplySetArguments(const std::vector<std::string>& arguments, YAML::Node document, ValueOrigins* origins);

}  // namespace perch
