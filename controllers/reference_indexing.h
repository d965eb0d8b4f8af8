// How a controller looks up its reference on the plan: at the current time, or at the planned
// instant whose horizontal position equals the vehicle's current x (the paper's section 4.3, "Mod").
// Shared by the tracking law (controllers/tracking.h) and TVLQR (controllers/tvlqr.h).
#pragma once

#include <span>

#include "engine/core/enum_names.h"
#include "engine/core/model.h"
#include "engine/core/plan.h"

namespace perch {

enum class ReferenceIndexing {
  kTime,      // the reference at t: GTC as the paper's section 4.1 states it
  kPosition,  // the reference at t(x), the plan's time at the vehicle's x: the x error is zero by
              // construction and the reference follows the vehicle's progress instead of the clock
};
inline constexpr EnumName<ReferenceIndexing> kReferenceIndexingNames[] = {
    {ReferenceIndexing::kTime, "time"},
    {ReferenceIndexing::kPosition, "position"}};
constexpr std::span<const EnumName<ReferenceIndexing>> NamesOf(ReferenceIndexing) { return kReferenceIndexingNames; }

// The plan time at which the reference is taken: t_s itself, or Plan::TimeAtPosition(x). Both
// controllers look the point up with Plan::AtTime of this time (Plan::AtPosition is the same).
inline double ReferenceTime(ReferenceIndexing indexing, double t_s, const State& state, const Plan& plan) {
  return indexing == ReferenceIndexing::kTime ? t_s : plan.TimeAtPosition(state[kX]);
}

}  // namespace perch
