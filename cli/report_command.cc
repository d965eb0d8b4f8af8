// `perch report DIR`: (re)draws the figures and writes DIR/index.html from the results that
// perch mc or perch sweep left in DIR.
#include "cli/commands.h"

#include <filesystem>
#include <iostream>

#include "cli/cli_command.h"
#include "cli/cli_support.h"
#include "reports/pages/report_assets.h"

namespace perch {

void AddReportCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto dir = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* report = app.add_subcommand(
      "report", "Write DIR/index.html (summary tables, figures, the resolved config; readable offline) from the "
                "output folder of perch mc or perch sweep. Figures need python3 with matplotlib; without them the "
                "page says so and keeps its tables.");
  SetExample(report, "perch report runs/paper_mc   (rewrites runs/paper_mc/index.html)");
  report->add_option("dir", *dir, "Output folder of perch mc or perch sweep")->required()->check(NonEmptyPath());
  report->add_flag("--quiet", *quiet, "Print nothing on success");
  commands->Add(report, [dir, quiet]() -> int {
    // The report goes into the run folder it reads, by design: through its manifest and its lock.
    if (std::error_code ec; std::filesystem::is_directory(*dir, ec)) {
      Status inputs = HasReportableResults(*dir);
      if (inputs.ok()) inputs = CheckReportInputs(*dir);
      if (!inputs.ok()) return ReportStatus(inputs);  // bad input, checked before the lock file is made
    }
    OutputFolder folder;
    OutputFolderOptions options;
    options.dir = *dir;
    options.option = "DIR";
    options.command = "perch report";
    options.in_place = true;
    options.writes = kReportNames;
    if (const int code = OpenOutputFolderOrComplain(folder, options); code != kExitSuccess) return code;
    if (Status s = MakeReport(folder, ReportOptionsFor(*quiet)); !s.ok()) return ReportStatus(s);
    if (!*quiet) std::cout << "wrote " << *dir << "/index.html\n";
    return kExitSuccess;
  });
}

}  // namespace perch
