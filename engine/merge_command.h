// `perch merge DIR...`: joins the shard folders of `perch mc --shard K/N` (reports/mc_merge.h).
#pragma once

#include "engine/cli_command.h"

namespace perch {

void AddMergeCommand(CLI::App& app, const CliContext& context, CommandList* commands);

}  // namespace perch
