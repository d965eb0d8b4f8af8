// `perch validate CONFIG`: check a study and print every value it resolves to, without running it.
#include <iostream>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"

namespace perch {

void AddValidateCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto config = std::make_shared<std::string>();
  CLI::App* validate = app.add_subcommand(
      "validate", "Check a study file and print the resolved study (every value used, defaults included) "
                  "without running it.");
  validate->add_option("config", *config, "Study YAML file")->required();
  commands->Add(validate, [config] {
    Study study;
    if (!LoadStudyOrComplain(*config, &study)) return static_cast<int>(kExitBadInput);
    std::cout << "# " << study.source << ": valid. Resolved study (every value used):\n"
              << study.resolved_yaml << "# " << PlanSummary(study);
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace perch
