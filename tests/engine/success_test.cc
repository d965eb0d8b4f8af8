// Tests for engine/success.h: each criterion's margin, its sign and its value on hand-made
// outcomes, the verdict, no contact, and the criteria checks.
#include "engine/success.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

constexpr double kHalfPi = std::numbers::pi / 2.0;

// A contact exactly on the plan's ideal: U = 0.66, W = 0, theta = pi/2, q = 0, z = target.
Outcome IdealContact(double target_z_m) {
  Outcome o;
  o.kind = OutcomeKind::kContact;
  o.time_s = 0.4;
  o.state[kU] = 0.66;
  o.state[kPitch] = kHalfPi;
  o.state[kZ] = target_z_m;
  return o;
}

double Margin(const Verdict& v, Criterion c) { return v.margins[static_cast<std::size_t>(c)]; }

// The envelope used below, written out (the defaults may be retuned; these numbers are the test's).
SuccessCriteria Envelope() {
  SuccessCriteria c;
  c.min_normal_speed_mps = 0.3;
  c.max_normal_speed_mps = 1.2;
  c.max_tangential_speed_mps = 0.2;
  c.pitch_tolerance_rad = 0.1;
  c.max_pitch_rate_radps = 2.0;
  c.height_tolerance_m = 0.05;
  c.max_contact_time_s = 0.6;
  return c;
}

TEST(SuccessTest, IdealContactPassesWithTheFullMargins) {
  const SuccessCriteria c = Envelope();  // U in [0.3, 1.2], |W| <= 0.2, 0.1 rad, 2 rad/s, 0.05 m, 0.6 s
  const Verdict v = Judge(c, 0.5, IdealContact(0.5));
  EXPECT_TRUE(v.contact);
  EXPECT_TRUE(v.success);
  // Margins are differences of the given numbers: 1e-15 covers their rounding.
  EXPECT_NEAR(Margin(v, Criterion::kMinNormalSpeed), 0.66 - 0.3, 1e-15);
  EXPECT_NEAR(Margin(v, Criterion::kMaxNormalSpeed), 1.2 - 0.66, 1e-15);
  EXPECT_EQ(Margin(v, Criterion::kTangentialSpeed), 0.2);
  EXPECT_EQ(Margin(v, Criterion::kPitch), 0.1);
  EXPECT_EQ(Margin(v, Criterion::kPitchRate), 2.0);
  EXPECT_EQ(Margin(v, Criterion::kHeight), 0.05);
  EXPECT_NEAR(Margin(v, Criterion::kContactTime), 0.2, 1e-15);
  for (std::size_t i = 0; i < kCriterionCount; ++i) EXPECT_TRUE(v.Passes(static_cast<Criterion>(i)));
}

// Each criterion violated alone: its margin is negative by the stated amount, the others stay
// positive, and the verdict fails.
TEST(SuccessTest, EachCriterionFailsAloneWithItsSignedMargin) {
  const SuccessCriteria c = Envelope();
  struct Violation {
    Criterion criterion;
    void (*apply)(Outcome*);
    double margin;
  };
  const Violation violations[] = {
      {Criterion::kMinNormalSpeed, [](Outcome* o) { o->state[kU] = 0.25; }, -0.05},
      {Criterion::kMaxNormalSpeed, [](Outcome* o) { o->state[kU] = 1.5; }, -0.3},
      {Criterion::kTangentialSpeed, [](Outcome* o) { o->state[kW] = -0.35; }, -0.15},  // |W| counts
      {Criterion::kTangentialSpeed, [](Outcome* o) { o->state[kW] = 0.35; }, -0.15},
      {Criterion::kPitch, [](Outcome* o) { o->state[kPitch] = kHalfPi - 0.3; }, -0.2},
      {Criterion::kPitch, [](Outcome* o) { o->state[kPitch] = kHalfPi + 0.3; }, -0.2},
      {Criterion::kPitchRate, [](Outcome* o) { o->state[kQ] = -2.5; }, -0.5},
      {Criterion::kHeight, [](Outcome* o) { o->state[kZ] = 0.5 - 0.08; }, -0.03},
      {Criterion::kHeight, [](Outcome* o) { o->state[kZ] = 0.5 + 0.08; }, -0.03},
      {Criterion::kContactTime, [](Outcome* o) { o->time_s = 0.75; }, -0.15},
  };
  for (const Violation& violation : violations) {
    Outcome o = IdealContact(0.5);
    violation.apply(&o);
    const Verdict v = Judge(c, 0.5, o);
    const std::string name = ToString(violation.criterion);
    EXPECT_TRUE(v.contact) << name;
    EXPECT_FALSE(v.success) << name;
    // 1e-12: differences of numbers of order 1 and pi/2 +- 0.3.
    EXPECT_NEAR(Margin(v, violation.criterion), violation.margin, 1e-12) << name;
    EXPECT_FALSE(v.Passes(violation.criterion)) << name;
    for (std::size_t i = 0; i < kCriterionCount; ++i) {
      const auto other = static_cast<Criterion>(i);
      if (other == violation.criterion) continue;
      // The speed pair: a too-slow contact is comfortably inside the maximum, and so on.
      EXPECT_TRUE(v.Passes(other)) << name << " also failed " << ToString(other);
    }
  }
}

TEST(SuccessTest, AMarginOfExactlyZeroPasses) {
  SuccessCriteria c = Envelope();
  c.max_normal_speed_mps = 0.66;
  const Verdict v = Judge(c, 0.5, IdealContact(0.5));
  EXPECT_EQ(Margin(v, Criterion::kMaxNormalSpeed), 0.0);
  EXPECT_TRUE(v.success);
}

TEST(SuccessTest, NoContactIsNoSuccessAndNanMargins) {
  const SuccessCriteria c = Envelope();
  for (const OutcomeKind kind : {OutcomeKind::kGroundStrike, OutcomeKind::kTimeout, OutcomeKind::kTooManySteps,
                                 OutcomeKind::kNonFinite, OutcomeKind::kSolverFailure}) {
    Outcome o = IdealContact(0.0);  // a perfect state, but not a contact
    o.kind = kind;
    const Verdict v = Judge(c, 0.0, o);
    EXPECT_FALSE(v.contact) << ToString(kind);
    EXPECT_FALSE(v.success) << ToString(kind);
    for (std::size_t i = 0; i < kCriterionCount; ++i) {
      EXPECT_TRUE(std::isnan(v.margins[i])) << ToString(kind) << " " << ToString(static_cast<Criterion>(i));
      EXPECT_FALSE(v.Passes(static_cast<Criterion>(i)));
    }
  }
}

TEST(SuccessTest, NamesAndUnits) {
  EXPECT_EQ(ToString(Criterion::kMinNormalSpeed), "min_normal_speed");
  EXPECT_EQ(ToString(Criterion::kContactTime), "contact_time");
  EXPECT_EQ(UnitOf(Criterion::kTangentialSpeed), "m/s");
  EXPECT_EQ(UnitOf(Criterion::kPitch), "rad");
  EXPECT_EQ(UnitOf(Criterion::kPitchRate), "rad/s");
  EXPECT_EQ(UnitOf(Criterion::kHeight), "m");
  EXPECT_EQ(UnitOf(Criterion::kContactTime), "s");
  for (std::size_t i = 0; i < kCriterionCount; ++i) {
    EXPECT_NE(ToString(static_cast<Criterion>(i)), "unknown");
    EXPECT_NE(UnitOf(static_cast<Criterion>(i)), "");
  }
}

TEST(SuccessTest, RejectsBadCriteria) {
  SuccessCriteria zero_pitch;
  zero_pitch.pitch_tolerance_rad = 0.0;
  SuccessCriteria inverted = Envelope();
  inverted.min_normal_speed_mps = 1.5;
  SuccessCriteria nan_time;
  nan_time.max_contact_time_s = std::nan("");
  struct BadCase { SuccessCriteria criteria; const char* message; };
  const BadCase cases[] = {
      {zero_pitch, "success.pitch_tolerance_rad = 0. Violated constraint: pitch_tolerance_rad > 0"},
      {inverted, "success.min_normal_speed_mps = 1.5. Violated constraint: 0 <= min_normal_speed_mps < "
                 "max_normal_speed_mps (1.2)"},
      {nan_time, "success.max_contact_time_s = nan. Violated constraint: max_contact_time_s > 0"},
  };
  for (const BadCase& bad : cases) {
    Status status;
    EXPECT_FALSE(IsOk(status = bad.criteria.IsValid()));
    EXPECT_THAT(status.message, HasSubstr(bad.message));
  }
  Status status;
  EXPECT_TRUE(IsOk(status = SuccessCriteria{}.IsValid()));
}

}  // namespace
}  // namespace perch
