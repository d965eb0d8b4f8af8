// `perch sensitivity CONFIG`: contact sensitivities at the nominal point, a linearised envelope
// beside a Monte Carlo one, and the worst-case direction of initial error per criterion.
#pragma once

#include "engine/cli_command.h"

namespace perch {

void AddSensitivityCommand(CLI::App& app, const CliContext& context, CommandList* commands);

}  // namespace perch
