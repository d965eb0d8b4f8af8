// `perch validate CONFIG`: check a study and print every value it resolves to, without running it;
// warn (stderr) where a dispersion can leave no physical plant, with its probability, and where a
// derived quantity is implausible for a perching quadrotor (engine/study/plausibility.h); and, for
// each relative dispersion, the absolute (additive) spread it resolves to.
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "engine/sampling/plant_validity.h"
#include "engine/study/plausibility.h"

namespace perch {

void AddValidateCommand(CLI::App& app, const CliContext& /*context*/, CommandList* commands) {
  auto config = std::make_shared<std::string>();
  auto overrides = std::make_shared<StudyOverrides>();
  CLI::App* validate = app.add_subcommand(
      "validate", "Check a study file and print the resolved study (every value used, defaults included) "
                  "without running it.");
  SetExample(validate, "perch validate configs/paper_mc.yaml");
  validate->add_option("config", *config, "Study YAML file")->required();
  AddSetOption(validate, overrides.get());
  commands->Add(validate, [config, overrides] {
    Study study;
    if (!LoadStudyOrComplain(*config, &study, *overrides)) return static_cast<int>(kExitBadInput);
    // A dispersion that may leave no physical plant (or one that cannot hover) loads, with a warning.
    std::vector<std::string> warnings = DispersionWarnings(study.vehicle, study.monte_carlo.perturbations);
    // A unit slip (grams as kg) leaves every value valid and the study meaningless: say which quantity.
    for (std::string& line : PlausibilityWarnings(study)) warnings.push_back(std::move(line));
    for (const std::string& line : warnings) std::cerr << "perch: warning: " << study.source << ": " << line << "\n";
    std::cout << "# " << study.source << ": valid. Resolved study (every value used):\n"
              << study.resolved_yaml;
    // A relative dispersion's numbers are fractions of the nominal value: say what they resolve to.
    // (Additive ones, the default, are their own absolute spread and print nothing more.)
    for (const PerturbationSpec& p : study.monte_carlo.perturbations) {
      if (p.scale != DispersionScale::kRelative) continue;
      std::cout << "# monte_carlo.perturbations." << ToString(p.target) << ": " << DescribeDispersion(p) << "\n";
    }
    std::cout << "# " << PlanSummary(study);
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace perch
