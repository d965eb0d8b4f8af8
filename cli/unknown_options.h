// What a mistyped option most likely meant. CLI11 reports `perch mc s.yaml --sampels 10` as "The
// following arguments were not expected: 10 --sampels", and `perch replay RUN --samples 3` as
// "--sample is required": neither names the option the user reached for.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace perch {

// "perch mc: no such option --sampels (did you mean --samples?)" for the first option-like word of
// `args` (argv without the program) that the chosen subcommand (or bare perch) does not have; empty
// when every option is known. The suggestion is the known long option closest in edit distance,
// offered only when at most a third of its letters differ.
std::string UnknownOptionHint(CLI::App& app, const std::vector<std::string>& args);

}  // namespace perch
