// Tests for controllers/reference_indexing.h: by time the reference time is the clock, by position
// it is the plan's time at the vehicle's x whatever the clock and the rest of the state, and the
// enum's names round-trip through text as a study writes them.
#include "controllers/reference_indexing.h"

#include <gtest/gtest.h>

#include "tests/controllers/reference_fixtures.h"

namespace perch {
namespace {

TEST(ReferenceIndexingTest, ByTimeIsTheClockAndByPositionThePlansTimeAtX) {
  const VehicleParams v;
  const Plan plan = DefaultPlan(v);
  for (const double x : {plan.start().x_m - 0.1, -0.5, -0.1, plan.contact().x_m + 0.02}) {
    State s = OnReference(plan.AtTime(0.1));
    s[kX] = x;
    for (const double t : {-0.02, 0.0, 0.17, 0.9}) {
      EXPECT_EQ(ReferenceTime(ReferenceIndexing::kTime, t, s, plan), t);
      EXPECT_EQ(ReferenceTime(ReferenceIndexing::kPosition, t, s, plan), plan.TimeAtPosition(x)) << x << ", " << t;
    }
  }
}

TEST(ReferenceIndexingTest, NamesRoundTripThroughText) {
  EXPECT_EQ(ToString(ReferenceIndexing::kTime), "time");
  EXPECT_EQ(ToString(ReferenceIndexing::kPosition), "position");
  for (const ReferenceIndexing indexing : {ReferenceIndexing::kTime, ReferenceIndexing::kPosition}) {
    ReferenceIndexing parsed = ReferenceIndexing::kTime;
    ASSERT_TRUE(FromString(ToString(indexing), &parsed));
    EXPECT_EQ(parsed, indexing);
  }
  ReferenceIndexing untouched = ReferenceIndexing::kPosition;
  EXPECT_FALSE(FromString("clock", &untouched));
  EXPECT_EQ(untouched, ReferenceIndexing::kPosition);
}

}  // namespace
}  // namespace perch
