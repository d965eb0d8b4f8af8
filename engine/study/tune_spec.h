// The `tune:` section of a study: which numeric options of a controller variant `perch tune` tunes
// (bounds and scale), on how many training and validation samples with which seeds, the optimiser
// pipeline and its budget, and the smooth surrogate of the success rate it maximises. Only the
// specification and the surrogate live here; sweeps/tuner.h runs the search and
// engine/study/section_readers.cc reads the section.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/enum_names.h"
#include "engine/success.h"

namespace perch {

enum class TuneScale { kLog, kLinear };
inline constexpr EnumName<TuneScale> kTuneScaleNames[] = {{TuneScale::kLog, "log"}, {TuneScale::kLinear, "linear"}};
constexpr std::span<const EnumName<TuneScale>> NamesOf(TuneScale) { return kTuneScaleNames; }

// A global stage of NLopt's derivative-free algorithms, then a local polish from its best point.
enum class TuneAlgorithm { kCrs2Bobyqa, kDirectBobyqa, kIsresSbplx, kCrs2Sbplx, kBobyqa };
inline constexpr EnumName<TuneAlgorithm> kTuneAlgorithmNames[] = {{TuneAlgorithm::kCrs2Bobyqa, "crs2+bobyqa"},
                                                                  {TuneAlgorithm::kDirectBobyqa, "direct_l+bobyqa"},
                                                                  {TuneAlgorithm::kIsresSbplx, "isres+sbplx"},
                                                                  {TuneAlgorithm::kCrs2Sbplx, "crs2+sbplx"},
                                                                  {TuneAlgorithm::kBobyqa, "bobyqa"}};
constexpr std::span<const EnumName<TuneAlgorithm>> NamesOf(TuneAlgorithm) { return kTuneAlgorithmNames; }

// How a criterion's margin is made comparable with the others before the smallest is taken.
enum class MarginScale { kEnvelope, kNone };
inline constexpr EnumName<MarginScale> kMarginScaleNames[] = {{MarginScale::kEnvelope, "envelope"},
                                                              {MarginScale::kNone, "none"}};
constexpr std::span<const EnumName<MarginScale>> NamesOf(MarginScale) { return kMarginScaleNames; }

// One tuned option: a numeric key of the controller entry (position_gain_Npm, x_error_m, ...).
struct TuneParameter {
  std::string key;
  double min = 0.0;  // 0: tune.relative_min x the variant's value
  double max = 0.0;  // 0: tune.relative_max x the variant's value
  TuneScale scale = TuneScale::kLog;
};

struct TuneSpec {
  std::vector<TuneParameter> parameters;  // empty: the type's defaults (DefaultTuneKeys)
  double relative_min = 0.2;              // default bounds, as multiples of the variant's value
  double relative_max = 5.0;
  std::int64_t training_samples = 2000;
  std::int64_t validation_samples = 10000;
  std::uint64_t seed = 16;             // the training samples and the optimiser's own randomness
  std::uint64_t validation_seed = 17;  // the held-out samples
  std::int64_t max_evaluations = 1500;
  TuneAlgorithm algorithm = TuneAlgorithm::kDirectBobyqa;  // the better of docs/tuning.md's comparison
  double global_fraction = 0.7;  // share of max_evaluations given to the global stage
  double temperature = 0.05;     // of the logistic, in normalised margin
  double no_contact_margin = -1.0;  // the normalised margin of a run without contact
  MarginScale margin_scale = MarginScale::kEnvelope;
};

// The options a `tune:` without `parameters` tunes for controller type `type` (gtc, mod: the four
// feedback gains; tvlqr: its six state tolerances and the thrust deviation, the moment deviation
// fixing the scale that Bryson's rule leaves free); empty for a type without defaults.
std::vector<std::string> DefaultTuneKeys(const std::string& type);

// The divisor of each criterion's margin: with kEnvelope the envelope's half-width (the speed
// window's half-width, the tolerance or limit of the others), so that 1 is the centre; with kNone 1.
std::array<double, kCriterionCount> MarginScales(const SuccessCriteria& criteria, MarginScale scale);

// One run's share of the surrogate: the logistic of its smallest normalised margin over
// `temperature` (no_contact_margin without contact), in (0, 1).
double SurrogateTerm(const Verdict& verdict, const std::array<double, kCriterionCount>& scales,
                     const TuneSpec& tune);

}  // namespace perch
