// `perch report DIR`: the report (index.html with figures) of a perch mc or perch sweep folder.
#pragma once

#include "engine/cli_command.h"

namespace perch {
void AddReportCommand(CLI::App& app, const CliContext& context, CommandList* commands);
}  // namespace perch
