// perch tune as a library: a controller variant's numeric options (the study's `tune:` section,
// engine/study/tune_spec.h) tuned to maximise a smooth surrogate of the success rate on fixed training
// samples (common random numbers), by an NLopt pipeline (a global stage, then a local polish), every
// candidate run through the batch runner on all cores; the tuned and untuned variants then run on
// held-out samples and are compared (Wilson intervals, the paired McNemar test). The sums over
// samples run in sample order and NLopt's randomness is seeded from tune.seed, so the tuned values
// are the same bits on any number of threads. It prints nothing: cli/tune_command.cc is the caller.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/statistics.h"
#include "engine/core/status.h"
#include "engine/run_control.h"
#include "engine/study/study.h"

namespace perch {

// One tuned option with its resolved bounds (absolute, in the option's unit).
struct TunedParameter {
  std::string key;
  double initial = 0.0;  // the variant's own value
  double min = 0.0;
  double max = 0.0;
  TuneScale scale = TuneScale::kLog;
};

struct TuneEvaluation {
  std::vector<double> values;    // one per parameter
  double surrogate = 0.0;        // mean of SurrogateTerm over the training samples
  std::int64_t successes = 0;    // exact, on the same samples
  std::string stage;             // "initial", the global or the local algorithm
  std::string error;             // non-empty: the candidate could not be built (surrogate 0)
};

struct TuneStage {
  std::string algorithm;  // NLopt's name ("GN_CRS2_LM")
  std::int64_t max_evaluations = 0;
  std::int64_t evaluations = 0;
  std::string stop_reason;  // NLopt's result ("MAXEVAL_REACHED", "XTOL_REACHED", "FORCED_STOP")
};

// The held-out comparison of the tuned (a) and untuned (b) variant on the same samples.
struct HeldOutCheck {
  std::uint64_t seed = 0;
  std::int64_t samples = 0;  // valid ones (an invalid_sample is in no rate, as in perch mc)
  std::int64_t tuned_successes = 0;
  std::int64_t untuned_successes = 0;
  McNemarResult mcnemar{};  // a: tuned, b: untuned
};

struct TuneResult {
  std::string controller;  // the entry's name
  std::string type;
  std::vector<TunedParameter> parameters;
  std::vector<TuneEvaluation> evaluations;  // in order; [0] is the variant's own values
  std::size_t best = 0;                     // the evaluation of the highest surrogate (the earliest of equals)
  std::vector<TuneStage> stages;
  bool complete = false;  // false: interrupted, `best` is the best point so far
  double wall_seconds = 0.0;
  int threads = 0;
  std::int64_t training_samples = 0;
  std::int64_t training_valid = 0;  // of them, those not invalid_sample (the rates' denominator)
  bool validated = false;
  HeldOutCheck validation;
  double TrainingRate(std::size_t evaluation) const;  // successes / training_samples
};

struct TunerOptions {
  // Threads, the stop flag (stop after the current batch block) and the progress: while tuning,
  // updated after each evaluation with the evaluations done and the best so far as its detail
  // (BestSoFarText); during the held-out runs with the samples done of both variants. The caller
  // starts and finishes each stretch; the block size is the tuner's own.
  RunControl control;
};

// The progress detail while tuning: the best surrogate so far and its training rate.
std::string BestSoFarText(const TuneResult& result);

// The tuned options of controller `controller_index`: the study's tune.parameters, or the type's
// defaults, with bounds resolved against the variant's values. Bad input (Ceres style, naming
// tune.parameters.KEY) when an option is not a numeric option of the entry, a bound is bad, or the
// study has no perturbations to train on.
Status ResolveTuneParameters(const Study& study, std::size_t controller_index,
                             std::vector<TunedParameter>* parameters);

// Tunes controller `controller_index` of `study`; *result holds every evaluation and the best one,
// also when interrupted (complete false). Bad input for bad parameters.
Status TuneController(const Study& study, std::size_t controller_index, const TunerOptions& options,
                      TuneResult* result);

// Runs the tuned and untuned variant on tune.validation_samples drawn with tune.validation_seed (the
// samples `perch mc --seed V --samples N` of the tuned study runs) and fills result->validation.
// Stopped when interrupted (options.control.stop); bad input when the study cannot be sampled or built.
Status ValidateTuned(const Study& study, const TunerOptions& options, TuneResult* result);

// The study with each result's best values written into its controller entry: every controller
// kept, named <name>_tuned, with its tune section, loaded as any study is (its resolved_yaml is
// tuned.yaml). Internal when it does not load (the values lie inside bounds checked to build).
Status MakeTunedStudy(const Study& study, const std::vector<TuneResult>& results, Study* tuned);

// tune.json: the settings, and per controller every evaluation, the stages, the best point and the
// held-out check.
nlohmann::json TuneJson(const Study& study, const std::vector<TuneResult>& results);

// The lines perch tune prints: per controller, the tuned values and the held-out rates.
std::string TuneSummaryText(const Study& study, const std::vector<TuneResult>& results);

}  // namespace perch
