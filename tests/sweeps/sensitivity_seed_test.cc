// The sensitivity seed of adaptive refinement (sweeps/sensitivity_seed.h): the boundary test on
// hand-made linear models against a dense scan of engine/success.cc's Judge on the same linear
// state, the thin-band cases the plain corner rule cannot see, and the seed built from real
// sensitivity runs (with its fallback when the nominal run never reaches the wall).
#include "sweeps/sensitivity_seed.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/run.h"
#include "sweeps/sweep.h"
#include "tests/sweeps/sweep_test_study.h"

namespace perch {
namespace {

// Inside every default criterion (engine/success.h) at the nominal point.
LinearContactModel Nominal() {
  LinearContactModel m;
  m.nominal = {0.7, 0.0, std::numbers::pi / 2.0, 0.0, 0.0, 0.5};  // U, W, theta, q, z, t
  return m;
}

Outcome LinearOutcome(const ContactValues& y) {
  Outcome o;
  o.kind = OutcomeKind::kContact;
  o.state[kU] = y[0];
  o.state[kW] = y[1];
  o.state[kPitch] = y[2];
  o.state[kQ] = y[3];
  o.state[kZ] = y[4];
  o.time_s = y[5];
  return o;
}

// Independent truth: on a dense set of points of the square, does Judge (on the linear state) find
// both a success and a failure?
bool ScanSeesBoth(const LinearContactModel& m, const SuccessCriteria& c, std::array<double, 2> lo,
                  std::array<double, 2> hi) {
  const int n = 201;
  bool success = false, failure = false;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const std::array<double, 2> v = {lo[0] + (hi[0] - lo[0]) * a / (n - 1), lo[1] + (hi[1] - lo[1]) * b / (n - 1)};
      (Judge(c, 0.0, LinearOutcome(m.At(v))).success ? success : failure) = true;
    }
  }
  return success && failure;
}

std::vector<std::array<double, 2>> Square(std::array<double, 2> lo, std::array<double, 2> hi) {
  return {{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}};
}

TEST(SensitivitySeedTest, SpeedBandInsideFailingEndsIsSeen1d) {
  // U = 0.7 + 4 v: U_min = 0.3 is crossed at v = -0.1 and U_max = 1.2 at v = 0.125. Both ends of
  // [-0.3, 0.3] fail (too slow, too fast) with the same outcome, so the plain rule would settle the
  // interval; the success band between them is what the seed must see.
  LinearContactModel m = Nominal();
  m.columns = {{4.0, 0, 0, 0, 0, 0}};
  const SuccessCriteria c;
  EXPECT_FALSE(Judge(c, 0.0, LinearOutcome(m.At({-0.3, 0}))).success);
  EXPECT_FALSE(Judge(c, 0.0, LinearOutcome(m.At({0.3, 0}))).success);
  EXPECT_TRUE(LinearBoundaryCrosses(m, c, 0.0, {{-0.3, 0}, {0.3, 0}}));
  EXPECT_TRUE(LinearBoundaryCrosses(m, c, 0.0, {{-0.2, 0}, {-0.05, 0}}));  // one boundary inside
  EXPECT_FALSE(LinearBoundaryCrosses(m, c, 0.0, {{-0.05, 0}, {0.05, 0}}));  // all inside
  EXPECT_FALSE(LinearBoundaryCrosses(m, c, 0.0, {{0.15, 0}, {0.3, 0}}));    // all too fast
}

TEST(SensitivitySeedTest, TwoSidedBandBetweenEqualCornersIsSeen2d) {
  // W = 1.0 * v1: |W| <= 0.2 only in the band |v1| <= 0.2; corners at v1 = -0.5 and 0.5 both fail
  // the tangential criterion, by the same sign of margin.
  LinearContactModel m = Nominal();
  m.columns = {{0.5, 0, 0, 0, 0, 0}, {0, 1.0, 0, 0, 0, 0}};
  const SuccessCriteria c;
  EXPECT_TRUE(LinearBoundaryCrosses(m, c, 0.0, Square({-0.1, -0.5}, {0.1, 0.5})));
  EXPECT_FALSE(LinearBoundaryCrosses(m, c, 0.0, Square({-0.1, 0.3}, {0.1, 0.5})));
}

TEST(SensitivitySeedTest, ALineWhereAnotherCriterionFailsDoesNotRefine) {
  // U = 0.7 + 4 v0 is below U_min = 0.3 for every v0 < -0.1: the |W| <= 0.2 band crossing the
  // square [-0.3, -0.2] x [-0.5, 0.5] changes nothing there, the run fails either way.
  LinearContactModel m = Nominal();
  m.columns = {{4.0, 0, 0, 0, 0, 0}, {0, 1.0, 0, 0, 0, 0}};
  const SuccessCriteria c;
  EXPECT_FALSE(LinearBoundaryCrosses(m, c, 0.0, Square({-0.3, -0.5}, {-0.2, 0.5})));
  EXPECT_TRUE(LinearBoundaryCrosses(m, c, 0.0, Square({-0.15, -0.5}, {-0.05, 0.5})));  // U_min crossed too
}

TEST(SensitivitySeedTest, AgreesWithADenseScanOfJudge) {
  // Every criterion involved: pitch, pitch rate, height and time vary along the two axes too.
  LinearContactModel m = Nominal();
  m.columns = {{3.0, 0.4, 0.3, -5.0, 0.1, 0.2}, {-1.0, 1.1, -0.2, 4.0, 0.3, -0.4}};
  const SuccessCriteria c;
  int changes = 0, cases = 0;
  // Offsets that put no square corner exactly on a vertex of the linear success region (there the
  // region only touches the square, the clipping may keep that single point up to rounding and the
  // scan cannot tell: a measure-zero case either answer is right for).
  for (double x0 = -0.6123; x0 < 0.6; x0 += 0.15) {
    for (double y0 = -0.6071; y0 < 0.6; y0 += 0.15) {
      for (double side : {0.05, 0.15, 0.4}) {
        const std::array<double, 2> lo = {x0, y0}, hi = {x0 + side, y0 + side};
        const bool seed = LinearBoundaryCrosses(m, c, 0.0, Square(lo, hi));
        EXPECT_EQ(seed, ScanSeesBoth(m, c, lo, hi)) << "square [" << x0 << ", " << y0 << "] side " << side;
        changes += seed ? 1 : 0;
        ++cases;
      }
    }
  }
  // Both answers occur, or the comparison means nothing.
  EXPECT_GT(changes, 0);
  EXPECT_LT(changes, cases);
}

// The seed's linear model of each controller against full runs with a small error: contact speed
// within a few percent of the step.
void ExpectThePredictionOfSmallSteps(const Study& study) {
  const Grid grid(study, study.sweep);
  const SensitivitySeed seed = BuildSensitivitySeed(study, grid);
  ASSERT_EQ(seed.models.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(seed.models[k].has_value()) << seed.notes[k];
    ASSERT_EQ(seed.models[k]->columns.size(), 1u);
    // Against a full run with a small error: contact speed within a few percent of the step.
    Perturbation p{};
    const double step = 0.01;
    p[static_cast<std::size_t>(PerturbationTarget::kU0)] = step;
    Simulator simulator(study.simulation.solver);
    const RunResult r = RunOne(study, k, p, 0, &simulator);
    ASSERT_EQ(r.outcome.kind, OutcomeKind::kContact);
    const double predicted = seed.models[k]->At({step, 0})[0];
    const double nominal_u = seed.models[k]->nominal[0];
    EXPECT_NEAR(predicted, r.outcome.state[kU], 0.05 * std::fabs(r.outcome.state[kU] - nominal_u))
        << study.controllers[k].name;
  }
}

TEST(SensitivitySeedTest, BuiltFromSensitivitiesPredictsSmallSteps) {
  ExpectThePredictionOfSmallSteps(LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 5}]\n"));
}

// The same with both laws carrying the disturbance observer: its states ride in the sensitivities.
TEST(SensitivitySeedTest, BuiltFromSensitivitiesOfALawWithMemoryPredictsSmallSteps) {
  std::string yaml = SweepTestYaml("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 5}]\n");
  for (const char* type : {"type: gtc, ", "type: mod, "}) {
    ASSERT_NE(yaml.find(type), std::string::npos);
    yaml.replace(yaml.find(type), std::string(type).size(), std::string(type) + "disturbance_observer_radps: 20, ");
  }
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(yaml, "sweep_test.yaml", &study)));
  ASSERT_EQ(study.controllers[1].controller->States().continuous.size(), 2u);
  ExpectThePredictionOfSmallSteps(study);
}

TEST(SensitivitySeedTest, NoContactAtTheNominalPointIsANoteNotACrash) {
  Study study = LoadSweepTestStudy("  axes: [{target: u0_mps, min: -0.3, max: 0.3, points: 5}]\n");
  study.simulation.max_time_s = 0.05;  // stops long before the wall
  const Grid grid(study, study.sweep);
  const SensitivitySeed seed = BuildSensitivitySeed(study, grid);
  ASSERT_EQ(seed.models.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_FALSE(seed.models[k].has_value());
    EXPECT_NE(seed.notes[k].find("does not reach the wall"), std::string::npos) << seed.notes[k];
  }
  // The adaptive sweep goes on by the plain rule (a notice on stderr), and says so in its JSON.
  SweepOptions options;
  options.adaptive = true;
  SweepResult result;
  std::string error;
  ASSERT_TRUE(RunSweep(study, options, &result).ok());
  EXPECT_TRUE(result.seeded);
  EXPECT_EQ(result.seed_only_squares, 0u);
  const nlohmann::json j = SweepJson(study, grid, options, result);
  EXPECT_EQ(j["sensitivity_seed"]["variants"][1]["seeded"], false);
  EXPECT_NE(j["sensitivity_seed"]["variants"][1]["note"].get<std::string>().find("does not reach the wall"),
            std::string::npos);
}

}  // namespace
}  // namespace perch
