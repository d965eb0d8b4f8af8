// Whether a study is one of a perching quadrotor: the unit slips that leave every value valid but the
// study meaningless (grams typed as kilograms, degrees as radians). Two kinds: refusals, where a value
// makes the study meaningless (an initial pitch error beyond +-pi/2 starts the vehicle on its back;
// the pitch tolerance's own bound is in the success table), and `perch validate`'s warnings, each
// naming the derived quantity that is implausible and its value. Thresholds and reasons are stated
// here once, and in the format's description (engine/study/study_format.cc, rule "plausible").
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/sampling/distribution.h"
#include "engine/study/study.h"

namespace perch {

// The range a dispersion reaches: its support when bounded; mean +- 3 stddev for a normal (99.7 %),
// within a truncated normal's bounds.
struct Reach {
  double lo = 0.0, hi = 0.0;
  double Magnitude() const;  // max(|lo|, |hi|)
};
inline constexpr double kReachStddevs = 3.0;
Reach ReachOf(const Distribution& d);

// Refused: an initial pitch error (pitch0_rad) that reaches +-pi/2: the vehicle would start with its
// thrust pointing sideways or down, not on a perching approach (a pitch0_rad of +-5 is degrees typed
// as radians). kBadInput naming `path` and the reach.
Status CheckInitialPitchError(const Distribution& d, const std::string& path);

// The same for a case's pitch0_rad ("case NAME pitch0_rad = 5 ...").
Status CheckCaseInitialPitch(const Case& c);

// Warning thresholds (see the .cc for the reasons).
inline constexpr double kMinGyrationOverArm = 0.25;  // sqrt(I/m) / arm_length_m
inline constexpr double kMaxGyrationOverArm = 2.5;
inline constexpr double kMinManoeuvreSeconds = 0.05;  // T_est

// `perch validate`'s plausibility warnings, one line each, naming the derived quantity and its value:
// the radius of gyration against the arm length, a manoeuvre shorter than kMinManoeuvreSeconds, and an
// initial-state error (monte_carlo, sweep axis or case) whose reach is as large as the approach: x0_m
// or z0_m at least the approach distance, u0_mps at least the planned initial speed.
std::vector<std::string> PlausibilityWarnings(const Study& study);

}  // namespace perch
