// The success envelope at contact: which criteria a perch must meet, each with a signed margin
// (positive inside the envelope, negative outside, in the criterion's own unit). The defaults are
// chosen in docs/model.md ("Success envelope"); they are kept here and nowhere else.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/enum_names.h"
#include "engine/core/status.h"
#include "engine/outcome.h"

namespace perch {

enum class Criterion : std::size_t {
  kMinNormalSpeed = 0,  // U >= min_normal_speed_mps: enough speed to engage the pad
  kMaxNormalSpeed,      // U <= max_normal_speed_mps: the mechanism's load limit
  kTangentialSpeed,     // |W| <= max_tangential_speed_mps
  kPitch,               // |theta - pi/2| <= pitch_tolerance_rad
  kPitchRate,           // |q| <= max_pitch_rate_radps
  kHeight,              // |z - target_z| <= height_tolerance_m
  kContactTime,         // contact at t <= max_contact_time_s
  kCount
};
constexpr std::size_t kCriterionCount = static_cast<std::size_t>(Criterion::kCount);
inline constexpr EnumName<Criterion> kCriterionNames[] = {{Criterion::kMinNormalSpeed, "min_normal_speed"},
                                                           {Criterion::kMaxNormalSpeed, "max_normal_speed"},
                                                           {Criterion::kTangentialSpeed, "tangential_speed"},
                                                           {Criterion::kPitch, "pitch"},
                                                           {Criterion::kPitchRate, "pitch_rate"},
                                                           {Criterion::kHeight, "height"},
                                                           {Criterion::kContactTime, "contact_time"}};
static_assert(std::size(kCriterionNames) == kCriterionCount, "one name per criterion");
constexpr std::span<const EnumName<Criterion>> NamesOf(Criterion) { return kCriterionNames; }
// The criterion's unit, for headers ("m/s", "rad", ...).
std::string UnitOf(Criterion criterion);

// A pitch tolerance of pi/2 or more accepts a level vehicle (pitch 0) at the wall: no constraint.
inline constexpr double kMaxPitchToleranceRad = 1.5707963267948966;  // pi/2

struct SuccessCriteria {
  double min_normal_speed_mps = 0.3;
  double max_normal_speed_mps = 1.2;
  double max_tangential_speed_mps = 0.2;
  double pitch_tolerance_rad = 0.1;
  double max_pitch_rate_radps = 2.0;
  double height_tolerance_m = 0.05;
  double max_contact_time_s = 0.6;

  Status IsValid() const;  // kBadInput naming the key
};

struct Verdict {
  bool contact = false;  // the run ended in contact at all
  bool success = false;  // contact and every margin >= 0
  std::array<double, kCriterionCount> margins{};  // NaN without contact
  bool Passes(Criterion c) const { return margins[static_cast<std::size_t>(c)] >= 0.0; }
};

Verdict Judge(const SuccessCriteria& criteria, double target_z_m, const Outcome& outcome);

// The criteria a contact fails, bit c for Criterion c (0 without contact).
std::uint32_t FailingCriteria(const Verdict& verdict);
// What a run failed on, as failures.csv writes it: "invalid_sample", "no_contact", or the failing
// criteria joined by ';' ("" for a success).
std::string FailureText(OutcomeKind outcome, bool contact, std::uint32_t failing);

}  // namespace perch
