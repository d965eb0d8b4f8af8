// The subcommands of perch, one file each (cli/<name>_command.cc). Each adds its CLI11 options to
// the app and registers what runs when it is chosen; main.cc calls them in the order of --help.
#pragma once

#include "cli/cli_command.h"

namespace perch {

void AddCasesCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddSimulateCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddValidateCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddSchemaCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddMcCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddReplayCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddMergeCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddSweepCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddAblateCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddReportCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddGateCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddSensitivityCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddRareCommand(CLI::App& app, const CliContext& context, CommandList* commands);
void AddTuneCommand(CLI::App& app, const CliContext& context, CommandList* commands);

}  // namespace perch
