// What `perch sensitivity` reports for one controller, computed: the contact Jacobian at the nominal
// point (engine/sensitivity.h), the linearised contact envelope (normal approximation) beside a Monte
// Carlo one over the study's own perturbations, and the worst-case direction of error per criterion.
// reports/forms/sensitivity_report.h gives its text and JSON forms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/contact_quantities.h"
#include "engine/core/status.h"
#include "engine/run_control.h"
#include "engine/sensitivity.h"
#include "engine/study/study.h"
#include "engine/success.h"

namespace perch {

struct SensitivityAnalysisOptions {
  std::uint64_t mc_samples = 2000;  // Monte Carlo samples for the comparison, capped at the study's; 0: none
  RunControl control;               // threads (the stop flag and progress are not read yet)
};

// One contact quantity: mean, standard deviation and the 5 % and 95 % quantiles, linearised
// (nominal + J mean(p), var = sum_j (J_j sigma_j)^2, normal quantiles) and from Monte Carlo runs
// (contacts only; NaN quantiles without contacts).
struct QuantityEnvelope {
  double linear_mean = 0.0, linear_std = 0.0, linear_q05 = 0.0, linear_q95 = 0.0;
  double mc_mean = 0.0, mc_std = 0.0, mc_q05 = 0.0, mc_q95 = 0.0;
  std::size_t mc_contacts = 0;
};

// A criterion's worst-case direction: the unit vector (in standard deviations of the perturbed
// parameters) that lowers its margin fastest, and the linearised margin after a 1-std step that way.
struct WorstCaseDirection {
  Criterion criterion = Criterion::kMinNormalSpeed;
  double margin = 0.0;  // at the nominal contact
  double margin_after_1_std = 0.0;
  std::vector<std::pair<PerturbationTarget, double>> direction;  // the non-zero components, in parameter order
};

struct SensitivityAnalysis {
  ContactSensitivity sensitivity;  // nominal run and Jacobian columns, DefaultSensitivityParameters() order
  ContactValues nominal{};         // ContactQuantities(sensitivity.nominal)
  bool has_monte_carlo = false;    // the study has perturbations and options.mc_samples > 0
  std::uint64_t mc_samples = 0;
  std::array<QuantityEnvelope, kContactQuantityCount> envelope{};  // with has_monte_carlo
  std::vector<WorstCaseDirection> worst_cases;                     // one per criterion, in order
};

// Controller `controller_index` of the study. A failure of the sensitivity run (e.g. a discrete
// flight computer, no contact) is a Failure whose message starts with the controller's name.
Status AnalyzeSensitivity(const Study& study, std::size_t controller_index, const SensitivityAnalysisOptions& options,
                          SensitivityAnalysis* analysis);

}  // namespace perch
