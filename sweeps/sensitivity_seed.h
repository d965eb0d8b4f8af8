// The sensitivity seed of adaptive sweep refinement: per controller, the contact state linearised
// over the swept plane from one CVODES forward-sensitivity run at the nominal point
// (engine/sensitivity.h), and the test whether the linearised success boundary passes through a
// square of the grid, so that a square whose corners agree is still refined when a thin band or a
// boundary may pass between them.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact_quantities.h"
#include "engine/sensitivity.h"
#include "engine/study/study.h"
#include "engine/success.h"
#include "sweeps/grid.h"

namespace perch {

// One controller's contact quantities (engine/contact_quantities.h) as linear functions of the
// swept errors: y(v) = nominal + sum_a columns[a] * v[a], v[a] the error on sweep axis a.
struct LinearContactModel {
  ContactValues nominal{};
  std::vector<ContactValues> columns;  // one per sweep axis
  ContactValues At(const std::array<double, 2>& axis_values) const;
};

// True when the boundary of the linearised success region passes through the square (1-D: the
// segment) with these corners: some criterion's margin (engine/success.h), evaluated on the
// linearised contact state, changes sign inside it where every other criterion passes. Each
// criterion's margin is one linear side (U_min, U_max, t_max) or the smaller of two (|W|,
// |theta - pi/2|, |q|, |z - target|: tol - (y - c) and tol + (y - c)), so the linearised success
// region is convex (an intersection of half-planes), and the answer is exact for the linear model:
// the region meets the square (clipping the square by each half-plane leaves something) and does
// not contain it (some corner fails some side). A criterion whose zero line crosses the square
// where another criterion already fails does not refine it. `corners` are (axis-0, axis-1) values
// in order around the square; in 1-D the two ends, with axis 1 unused.
bool LinearBoundaryCrosses(const LinearContactModel& model, const SuccessCriteria& criteria, double target_z_m,
                           const std::vector<std::array<double, 2>>& corners);

struct SensitivitySeed {
  // Per controller variant (the study's order): the model, or none when the nominal sensitivity
  // run failed (then that controller refines by the plain rule alone, and `notes` says why).
  std::vector<std::optional<LinearContactModel>> models;
  std::vector<std::string> notes;  // empty when the model is there
  double wall_seconds = 0.0;
};

// One ComputeContactSensitivity per controller, with respect to the grid's swept targets only (the
// inner Monte Carlo's targets are left at their nominal zero). Never throws: a failure is a note.
SensitivitySeed BuildSensitivitySeed(const Study& study, const Grid& grid);

}  // namespace perch
