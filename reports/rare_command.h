// `perch rare CONFIG --controller NAME`: importance-sampling estimate of a rare failure probability.
#pragma once

#include "engine/cli_command.h"

namespace perch {

void AddRareCommand(CLI::App& app, const CliContext& context, CommandList* commands);

}  // namespace perch
