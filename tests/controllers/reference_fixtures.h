// What the controller tests start from: the default plan of a vehicle, and the state that sits
// exactly on a reference point.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "engine/core/model.h"
#include "engine/core/plan.h"
#include "engine/core/vehicle.h"

namespace perch {

inline Plan DefaultPlan(const VehicleParams& v) {
  Plan plan;
  Status status;
  EXPECT_TRUE(IsOk(status = Plan::Build(v, PlanOptions{}, &plan)));
  return plan;
}

// The vehicle exactly on the reference point (rotor speeds do not enter the laws).
inline State OnReference(const ReferencePoint& r) {
  State s{};
  s[kX] = r.x_m;
  s[kZ] = r.z_m;
  s[kU] = r.u_mps;
  s[kW] = r.w_mps;
  s[kPitch] = r.pitch_rad;
  s[kQ] = r.pitch_rate_radps;
  return s;
}

}  // namespace perch
