// perch: the command-line tool. Registers one subcommand per file (cli/commands.h); with none, runs
// the embedded default study. Exit codes follow cli/exit_codes.h.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "cli/embedded_config.h"
#include "cli/exit_codes.h"
#include "cli/mc_command.h"
#include "cli/unknown_options.h"
#include "engine/core/ode_integration.h"
#include "engine/mpi_ranks.h"
#include "reports/pages/report_assets.h"

namespace perch {
namespace {

// Where perch report finds its figure script (reports/pages/report_assets.h), as a second line.
std::string FiguresLine() {
  const FiguresScript script = LocateFiguresScript();
  return "figures: " + script.path + " (" + script.origin + ")";
}

// The folders an optimised SUNDIALS is loaded from: where setup.sh built it and, for an installed
// perch, the private copy `cmake --install` puts beside libperch (<prefix>/PERCH_PRIVATE_LIBDIR,
// found from this executable's own path). The install copies it there only from a build that linked
// the optimised one (PERCH_SUNDIALS_INSTALLED), so a folder of that name says nothing otherwise.
bool OptimisedSundialsFolder(const std::filesystem::path& loaded) {
  std::error_code error;
  const auto built = std::filesystem::weakly_canonical(PERCH_SUNDIALS_PREFIX "/lib", error);
  if (!error && loaded == built) return true;
  if (!PERCH_SUNDIALS_INSTALLED) return false;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return false;
  const auto installed = std::filesystem::weakly_canonical(exe.parent_path().parent_path() / PERCH_PRIVATE_LIBDIR, error);
  return !error && loaded == installed;
}

// Which SUNDIALS runs is read from the loaded library, not from the build's intent: a binary linked
// against Debian's copy (or given it by LD_LIBRARY_PATH) says so.
std::string VersionText() {
  const std::string cvodes = LoadedCvodesLibrary();
  std::error_code error;
  const auto loaded = std::filesystem::weakly_canonical(cvodes, error).parent_path();
  const bool optimised = !cvodes.empty() && !error && OptimisedSundialsFolder(loaded);
  return std::string("perch ") + PERCH_VERSION + " (SUNDIALS: " +
         (optimised ? "optimised build" : "Debian binary, unoptimised") + ", " +
         (cvodes.empty() ? "library not found" : std::filesystem::path(cvodes).lexically_normal().string()) + "; MPI: " +
         (McRanks::Available() ? "yes)" : "no, build with OpenMPI for mpirun)") + "\n" + FiguresLine();
}

int Main(int argc, char** argv) {
  CLI::App app{"perch: Monte Carlo robustness analysis of quadrotor perching controllers.\n"
               "With no subcommand, runs the embedded default study (" +
               std::string(kEmbeddedDefaultStudyName) + ") and writes perch-out/<study name>/mc/.\n"
               "Without --out, each command writes its own sub-folder of perch-out/<study name>/: mc, cases, "
               "sweep, sensitivity, tune, ablate_<controller>, replay, simulate."};
  app.set_version_flag("--version", VersionText());
  app.require_subcommand(0, 1);
  app.footer("Exit codes: 0 success, 1 a check failed, 2 bad input or usage, 3 run-time failure (I/O, or another "
             "perch holds the output folder's lock), 4 finished but its target not reached (mc --until-halfwidth at "
             "--max-samples), 130 interrupted (SIGINT), 143 terminated (SIGTERM); both keep what is done, marked "
             "incomplete.");
  McArguments defaults;  // no subcommand: the embedded default study
  CLI::Option* out = app.add_option("--out", defaults.out,
                                    "With no subcommand: the output folder (default perch-out/<study name>/mc, "
                                    "replaced on every run; a folder given here must be empty)")
                         ->check(NonEmptyPath());
  CLI::Option* set = AddSetOption(&app, &defaults.overrides);

  const CliContext context{PERCH_VERSION};
  CommandList commands;
  AddCasesCommand(app, context, &commands);
  AddSimulateCommand(app, context, &commands);
  AddValidateCommand(app, context, &commands);
  AddSchemaCommand(app, context, &commands);
  AddMcCommand(app, context, &commands);
  AddReplayCommand(app, context, &commands);
  AddMergeCommand(app, context, &commands);
  AddSweepCommand(app, context, &commands);
  AddAblateCommand(app, context, &commands);
  AddReportCommand(app, context, &commands);
  AddGateCommand(app, context, &commands);
  AddSensitivityCommand(app, context, &commands);
  AddRareCommand(app, context, &commands);
  AddTuneCommand(app, context, &commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const std::string hint = e.get_exit_code() == 0 ? "" : UnknownOptionHint(app, {argv + 1, argv + argc});
    if (!hint.empty()) {
      std::cerr << hint << "\n";  // it names the command: "perch mc: ..."
      return kExitBadInput;
    }
    const int code = app.exit(e);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }
  if (const CommandRunner* run = commands.Chosen()) {
    for (const CLI::Option* option : {out, set}) {
      if (option->count() == 0) continue;
      std::cerr << "perch: " << option->get_name() << " before the subcommand applies to bare `perch` only; give it "
                << "after the subcommand\n";
      return kExitBadInput;
    }
    return (*run)();
  }
  // Into perch-out/<study>/mc, perch's own folder: forced, so that it can be rerun (`bash setup.sh
  // run` twice); --force removes only perch's files there. A folder the user names follows the rule.
  defaults.force = defaults.out.empty();
  return RunMcCommand(defaults, context);
}

}  // namespace
}  // namespace perch

namespace perch {
namespace {

// Standard output is an output like any file: what a command printed (validate's verdict, mc's
// summary) must have reached it. std::cout shares stdio's buffer, so one flush finds a full disk or
// a closed pipe whichever wrote last; a failing command keeps its own exit code.
int CheckStandardOutput(int code) {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || !std::cout;
  if (!failed || code != kExitSuccess) return code;
  const std::string reason = errno != 0 ? std::strerror(errno) : "write error (a full disk, or a closed pipe or file)";
  return ReportStatus(Status::Failure("cannot write to standard output: " + reason));
}

}  // namespace
}  // namespace perch

int main(int argc, char** argv) {
  try {
    return perch::CheckStandardOutput(perch::Main(argc, argv));
  } catch (const std::bad_alloc&) {
    // Inputs whose memory can be known are refused up front (sweeps/sweep_memory.h, cases files);
    // anything else that runs out says so, not "internal error: std::bad_alloc".
    std::cerr << "perch: out of memory: the machine could not give perch the memory it asked for (a smaller "
                 "input, or more memory, is needed)\n";
    return perch::kExitRuntimeFailure;
  } catch (const std::exception& e) {
    std::cerr << "perch: internal error: " << e.what() << "\n";
    return perch::kExitRuntimeFailure;
  }
}
