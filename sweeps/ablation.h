// Which modelling choice drives the verdict: the variants of one controller under each modelling
// choice perch offers (the mixer, the attitude command, lag compensation, the two feedforwards and
// the initial rotor speeds), one choice changed at a time against the variant as the study
// configures it, or every combination (factorial), run as one Monte Carlo with the variants as its
// controllers, so every variant sees the same samples (common random numbers). Per variant: the
// success rate with its Wilson interval, McNemar's exact test against the configured variant, and
// the criterion whose failure count changes most. It lives in sweeps/ as the sweeps do: it derives
// studies from a study and runs them through the batch runner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/batch.h"
#include "engine/core/status.h"
#include "engine/mc_summary.h"
#include "engine/study/study.h"

namespace perch {

// One modelling choice: a key of a controller entry and every value it takes.
struct AblationFactor {
  std::string key;                  // "mixer", "pitch_command", ..., "initial_rotors"
  std::string code;                 // short form in variant names ("mix")
  std::vector<std::string> levels;  // every value, in its enum table's order (booleans: true, false)
  std::string configured;           // the ablated variant's value as the study configures it
};

// The factors perch ablates, in this order. A factor applies to a variant when its resolved entry
// has the key (gtc and mod have all six; tvlqr the mixer, lag compensation and initial rotors).
std::vector<std::string> AblationFactorKeys();

struct AblationVariant {
  std::string name;                  // its controller name in the ablation's study
  std::vector<std::string> values;   // per factor of the plan
  std::vector<std::string> changed;  // the keys whose value is not the configured one
};

struct AblationPlan {
  std::string controller;  // the variant taken apart
  bool factorial = false;
  std::vector<AblationFactor> factors;    // those that apply to the variant
  std::vector<AblationVariant> variants;  // variants[0] is the configured variant (under its own name)
  // The study the ablation runs: the base study with these variants as its controllers, every
  // factor written out on each, and without its sweep: and gate: sections (which name controllers
  // it no longer has). Its resolved form is the ablation's study.resolved.yaml, runnable by perch mc.
  Study study;
};

// One factor at a time: every other value of each factor, alone. Factorial: every combination of
// all values (2^6 = 64 for gtc and mod), the configured one first. A factor with more than two values
// contributes each of its other values (one at a time) or all of them (factorial). Bad input when
// the study has no controller `controller` or the ablation does not know one of its values.
Status MakeAblationPlan(const Study& study, const std::string& controller, bool factorial, AblationPlan* plan);

struct AblationOptions {
  RunControl control{.block_size = 256};  // small blocks: progress moves; the results do not depend on them
};

struct AblationResult {
  std::uint64_t samples = 0;       // samples run (each through every variant)
  std::uint64_t planned = 0;       // samples the study asks for
  std::vector<VariantTally> tallies;       // per variant
  std::vector<PairedTable> against_configured;  // per variant: Paired(configured, variant); [0] unused
  bool interrupted = false;
  double wall_seconds = 0.0;
  int threads = 0;
};

// Runs the plan's study: monte_carlo.samples of its design, or its cases when it has no
// perturbations. Bad input when it has neither; an interrupted run is ok with result->interrupted.
Status RunAblation(const AblationPlan& plan, const AblationOptions& options, AblationResult* result);

// ablation.json: the factors, and per variant its values, rate, interval, test and most-changed
// criterion; with factorial, each factor's main effect (the mean rate over the variants at a value,
// minus the mean over those at the configured value).
nlohmann::json AblationJson(const AblationPlan& plan, const AblationResult& result);

// The table for the terminal.
std::string AblationSummaryText(const nlohmann::json& ablation);

}  // namespace perch
