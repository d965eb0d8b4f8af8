// Rare-failure estimation by importance sampling (engine/sampling/importance_sampling.h): for each criterion
// the contact sensitivities (engine/sensitivity.h) give a worst-case direction of error; full runs
// along it find the design point (the first failing run, a FORM-like search); the proposal is a
// defensive mixture of the nominal distribution and one component shifted to each design point.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "engine/run.h"
#include "engine/run_control.h"
#include "engine/study/study.h"
#include "engine/sampling/importance_sampling.h"

namespace perch {

struct RareOptions {
  std::string criterion = "any";    // a criterion name (engine/success.h) or "any" (not a success)
  std::uint64_t samples = 2000;     // importance samples
  std::uint64_t check_samples = 0;  // plain Monte Carlo samples for a side-by-side check (0: none)
  double max_beta = 6.0;            // how far (in standard-normal units) the design-point search goes
  double nominal_fraction = 0.2;    // the mixture's nominal share (bounds every weight by 1 / it)
  RunControl control;               // threads (the stop flag and progress are not read yet)
  // Called with every finished block of importance draws, in index order (e.g. records.csv).
  std::function<void(std::uint64_t first, std::span<const Perturbation>, std::span<const RunResult>)> on_block;
};

struct RareResult {
  std::string controller;
  std::vector<PerturbationTarget> targets;  // the non-fixed perturbations, in z order
  struct DesignPoint {
    std::string criterion;
    std::vector<double> direction;  // unit vector in z space
    double beta = 0.0;              // design point = beta * direction
    std::vector<double> shift;      // beta * direction: the proposal component's mean in z space
  };
  std::vector<DesignPoint> design_points;  // one per criterion with a failing run within max_beta
  double nominal_fraction = 1.0;           // the proposal's nominal share (1: plain sampling)
  // The importance estimate. With no failing draw, its interval is [0, zero-failure bound]: the
  // Clopper-Pearson 95 % upper limit of 0 failures in the nominal component's draws, which are
  // plain Monte Carlo samples of the study's own distribution (docs/rare_failures.md).
  WeightedEstimate importance;
  bool zero_failure_bound = false;
  std::int64_t nominal_draws = 0;     // draws of the nominal component
  std::int64_t nominal_failures = 0;  // failing among them
  bool has_plain = false;
  std::int64_t plain_failures = 0, plain_samples = 0;
  double plain_lower = 0.0, plain_upper = 0.0;  // Clopper-Pearson 95 %
};

// kBadInput for a study without a random perturbation or an unknown criterion; the sensitivities'
// Status when they fail (engine/sensitivity.h).
Status EstimateRareFailure(const Study& study, std::size_t controller_index, const RareOptions& options,
                           RareResult* result);

}  // namespace perch
