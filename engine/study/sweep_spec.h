// The `sweep:` section of a study: one or two targets swept over a uniform grid, each a
// perturbation target (an additive error) or a numeric option of one controller variant
// (`controllers.<name>.<option>`, absolute values: only that variant changes), each grid point either
// one deterministic run or an inner Monte Carlo over the study's other monte_carlo perturbations,
// and the knobs of adaptive refinement (sweeps/sweep.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/perturbation.h"

namespace perch {

struct SweepAxis {
  PerturbationTarget target = PerturbationTarget::kU0;  // unused when the axis sets a controller option
  // A controller option axis (`target: controllers.Mod.position_gain_Npm`): the variant's name and the
  // option's key; both empty for a perturbation axis.
  std::string controller;
  std::string option;
  // The option's value as the study configures it (the point a gain map marks); 0 for a perturbation axis.
  double configured_value = 0.0;
  double min = 0.0;  // additive error on `target` in its unit (u0_mps: m/s), or the option's absolute value
  double max = 0.0;
  int points = 2;    // grid points including both ends: the target (finest) resolution
  double Value(int index) const {
    return index == points - 1 ? max : min + (max - min) * static_cast<double>(index) / (points - 1);
  }
  bool sets_controller_option() const { return !controller.empty(); }
  // As the study writes it: "u0_mps" or "controllers.Mod.position_gain_Npm".
  std::string TargetName() const {
    return sets_controller_option() ? "controllers." + controller + "." + option : ToString(target);
  }
};

struct SweepSpec {
  std::vector<SweepAxis> axes;  // empty: the study has no sweep; else 1 or 2 distinct targets
  // 0: each grid point is one run with every other target at zero (deterministic).
  // N > 0: each grid point is N samples of the study's monte_carlo design without the swept
  // targets; the same N draws at every point (common random numbers), so maps are smooth and an
  // adaptive sweep evaluates a point with exactly the bits a uniform sweep would.
  std::int64_t inner_samples = 0;
  // Adaptive: the coarse grid takes every 2^refinement_levels-th point of each axis, and each
  // level halves the spacing only inside coarse cells that are not settled.
  int refinement_levels = 2;
  // A cell is settled when its corners agree, each at rate 0 or 1, and (inner Monte Carlo only)
  // each corner's 95 % Wilson half-width is at most this.
  double refine_halfwidth = 0.1;
  // Adaptive: also refine a square whose corners agree when the success boundary, with the contact
  // state linearised over the swept plane from one forward-sensitivity run per controller at the
  // nominal point, passes through it (sweeps/sensitivity_seed.h). false: the plain rule only. The
  // sensitivities are with respect to perturbation targets: a grid with an axis over a controller
  // option refines by the plain rule, with a notice (SweepResult::seed_notice).
  bool seed_with_sensitivities = true;

  bool enabled() const { return !axes.empty(); }
  bool sets_controller_options() const {
    for (const SweepAxis& a : axes) {
      if (a.sets_controller_option()) return true;
    }
    return false;
  }
};

}  // namespace perch
