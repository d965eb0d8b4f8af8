// Tests for engine/run.h: one run is the study's closed loop simulated from its perturbed initial
// state and judged against its envelope; an unphysical dispersed plant is an invalid sample (not
// simulated), one that cannot hover is flown and fails.
#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace perch {
namespace {

using ::testing::HasSubstr;

Study PaperCases() {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study)));
  return study;
}

TEST(RunTest, RunOneIsTheSimulationOfTheCaseJudgedByTheStudysEnvelope) {
  const Study study = PaperCases();
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kZ0)] = 0.02;  // Case5
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    Simulator simulator(study.simulation.solver);
    const RunResult result = RunOne(study, controller, p, 0, &simulator);
    // The same run assembled by hand from the pieces RunOne is documented to use.
    Simulator other(study.simulation.solver);
    const Outcome direct =
        other.Run(MakeClosedLoop(study, controller, p), MakeInitialState(study, controller, p), study.simulation.max_time_s);
    EXPECT_EQ(result.outcome.kind, direct.kind);
    EXPECT_EQ(result.outcome.time_s, direct.time_s);
    EXPECT_EQ(result.outcome.state, direct.state);
    const Verdict verdict = Judge(study.success, study.plan_options.target_z_m, direct);
    EXPECT_EQ(result.verdict.success, verdict.success);
    for (std::size_t i = 0; i < kCriterionCount; ++i) EXPECT_EQ(result.verdict.margins[i], verdict.margins[i]);
    // The perturbation reached the initial state: 2 cm above the planned start.
    EXPECT_EQ(MakeInitialState(study, controller, p)[kZ], study.plan.start().z_m + 0.02);
  }
}

// Issue 14: a sample whose perturbed start is below the floor flew on under it; it is a ground
// strike at t = 0 and a failure, for every controller.
TEST(RunTest, APerturbedStartBelowTheFloorIsAGroundStrikeAtTimeZeroAndAFailure) {
  const Study study = PaperCases();
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kZ0)] = -1.0;  // z = -1.475 m, the floor at -1 m
  ASSERT_LT(study.plan.start().z_m - 1.0, study.simulation.floor_z_m);
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    Simulator simulator(study.simulation.solver);
    const RunResult result = RunOne(study, controller, p, 0, &simulator);
    EXPECT_EQ(ToString(result.outcome.kind), "ground_strike");
    EXPECT_EQ(result.outcome.time_s, 0.0);
    EXPECT_FALSE(result.verdict.contact);
    EXPECT_FALSE(result.verdict.success);
  }
}

TEST(RunTest, TraceIsRecordedWhenAsked) {
  const Study study = PaperCases();
  Simulator simulator(study.simulation.solver);
  std::vector<TraceRow> trace;
  const RunResult result = RunOne(study, 0, Perturbation{}, 0, &simulator, &trace);
  ASSERT_EQ(result.outcome.kind, OutcomeKind::kContact);
  // trace_interval_s = 1 ms by default: 0.4 s of flight gives ~400 rows plus the contact.
  EXPECT_GT(trace.size(), 390u);
  EXPECT_EQ(trace.back().time_s, result.outcome.time_s);
}

TEST(RunTest, UnphysicalDispersedPlantIsAnInvalidSampleNotSimulated) {
  const Study study = PaperCases();
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kMass)] = -0.3;  // 0.235 - 0.3 < 0
  Simulator simulator(study.simulation.solver);
  const RunResult result = RunOne(study, 0, p, 0, &simulator);
  EXPECT_EQ(ToString(result.outcome.kind), "invalid_sample");
  EXPECT_THAT(result.outcome.message, HasSubstr("dispersed plant is not physical: plant.mass_kg = -0.065"));
  EXPECT_THAT(result.outcome.message, HasSubstr("Violated constraint: mass_kg > 0"));
  EXPECT_EQ(result.outcome.steps, 0);  // not simulated
  EXPECT_FALSE(result.verdict.contact);
  EXPECT_FALSE(result.verdict.success);
  for (const double m : result.verdict.margins) EXPECT_TRUE(std::isnan(m));
  // The simulator is untouched and still runs the next sample.
  EXPECT_EQ(RunOne(study, 0, Perturbation{}, 0, &simulator).outcome.kind, OutcomeKind::kContact);
}

TEST(RunTest, EachNonPhysicalPlantOrWindNamesItsConstraint) {
  const Study study = PaperCases();
  struct Bad { PerturbationTarget target; double value; const char* constraint; };
  const Bad cases[] = {
      {PerturbationTarget::kInertia, -0.002, "inertia_kgm2 > 0"},
      {PerturbationTarget::kThrustCoefficient, -0.002, "thrust_coefficient_Ns2 > 0"},
      {PerturbationTarget::kMotorGain, -25.0, "motor_gain_per_s > 0"},
      {PerturbationTarget::kMaxThrustRatio, -2.0, "max_thrust_ratio > 0"},
      {PerturbationTarget::kMinThrustRatio, -0.1, "min_thrust_ratio >= 0"},
      {PerturbationTarget::kDrag, -0.01, "drag_coefficient_Nspm >= 0"},
      {PerturbationTarget::kGustDuration, -0.1, "gust_duration_s >= 0"},
  };
  Simulator simulator(study.simulation.solver);
  for (const Bad& bad : cases) {
    Perturbation p{};
    p[static_cast<std::size_t>(bad.target)] = bad.value;
    const RunResult result = RunOne(study, 0, p, 0, &simulator);
    EXPECT_EQ(ToString(result.outcome.kind), "invalid_sample") << ToString(bad.target);
    EXPECT_THAT(result.outcome.message, HasSubstr(std::string("Violated constraint: ") + bad.constraint));
  }
}

TEST(RunTest, APlantTooHeavyToHoverIsFlownAndFailsAsCannotHover) {
  const Study study = PaperCases();
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kMass)] = 0.2;  // 0.435 kg > 1.8 * 0.235 = 0.423 kg
  Simulator simulator(study.simulation.solver);
  for (std::size_t controller = 0; controller < study.controllers.size(); ++controller) {
    const RunResult result = RunOne(study, controller, p, 0, &simulator);
    // The same plant flown by hand: the recorded end is the real one.
    Simulator other(study.simulation.solver);
    const Outcome flown =
        other.Run(MakeClosedLoop(study, controller, p), MakeInitialState(study, controller, p), study.simulation.max_time_s);
    EXPECT_EQ(ToString(result.outcome.kind), "cannot_hover");
    EXPECT_THAT(result.outcome.message, HasSubstr("dispersed plant cannot hover: plant.max_thrust_ratio = "));
    EXPECT_THAT(result.outcome.message, HasSubstr("Violated constraint: max_thrust_ratio > 1"));
    EXPECT_THAT(result.outcome.message, HasSubstr("flown anyway: it ended in " + ToString(flown.kind) + " at t = "));
    EXPECT_EQ(result.outcome.time_s, flown.time_s);
    EXPECT_EQ(result.outcome.state, flown.state);
    EXPECT_GT(result.outcome.steps, 0);
    EXPECT_FALSE(result.verdict.success);  // a real failure, whatever the flight did
  }
}

}  // namespace
}  // namespace perch
