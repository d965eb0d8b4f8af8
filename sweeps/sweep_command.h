// `perch sweep CONFIG [--adaptive] [--out DIR] [--no-report] [--threads T] [--quiet]`.
#pragma once

#include "engine/cli_command.h"

namespace perch {
void AddSweepCommand(CLI::App& app, const CliContext& context, CommandList* commands);
}  // namespace perch
