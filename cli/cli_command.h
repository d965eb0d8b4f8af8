// How a subcommand joins the perch tool: a function that adds its CLI11 options to the app and
// registers what runs when it is chosen. main.cc calls one such function per subcommand; a new
// subcommand lives in its own file and adds one line there.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace perch {

// What every subcommand may need from the tool itself. A stop flag is not here: StopOnSignals
// (cli/cli_support.h) raises its own around the runs that honour it.
struct CliContext {
  std::string engine_version;
};

using CommandRunner = std::function<int()>;  // returns an exit code (cli/exit_codes.h)

class CommandList {
 public:
  void Add(CLI::App* subcommand, CommandRunner run) { commands_.emplace_back(subcommand, std::move(run)); }
  // The runner of the parsed subcommand, or null when none was given.
  const CommandRunner* Chosen() const {
    for (const auto& [app, run] : commands_) {
      if (app->parsed()) return &run;
    }
    return nullptr;
  }

 private:
  std::vector<std::pair<CLI::App*, CommandRunner>> commands_;
};

}  // namespace perch
