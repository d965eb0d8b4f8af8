// The `gate:` section of a study: defaults, what it reads, and one test per rejected input.
#include "engine/study/gate_spec.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

std::string StudyText(const std::string& gate) {
  return "name: t\ncontrollers: [{name: A, type: gtc}, {name: B, type: mod}]\n" + gate;
}

std::string LoadError(const std::string& gate) {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(StudyText(gate), "s.yaml", &study), &error));
  return error;
}

TEST(GateSpecTest, AbsentSectionGivesTheDocumentedDefaults) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(StudyText(""), "s.yaml", &study)));
  EXPECT_EQ(study.gate.significance, 0.01);
  EXPECT_EQ(study.gate.max_success_rate_drop, 0.0);
  EXPECT_EQ(study.gate.max_solver_failure_increase, 0);
  EXPECT_TRUE(study.gate.envelope.empty());
  EXPECT_FALSE(study.gate.has_ab());
}

TEST(GateSpecTest, ReadsEveryKeyInOrder) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(StudyText("gate:\n  significance: 0.05\n  max_success_rate_drop: 0.01\n"
                                     "  max_solver_failure_increase: 3\n"
                                     "  envelope_tolerances:\n    u_mps: {q95: 0.04, q05: 0.02}\n"
                                     "    time_s: {q50: 0.01}\n  reference: A\n  candidate: B\n"),
                                     "s.yaml", &study)));
  const GateSpec& g = study.gate;
  EXPECT_EQ(g.significance, 0.05);
  EXPECT_EQ(g.max_success_rate_drop, 0.01);
  EXPECT_EQ(g.max_solver_failure_increase, 3);
  ASSERT_EQ(g.envelope.size(), 3u);
  EXPECT_EQ(g.envelope[0].quantity, "u_mps");
  EXPECT_EQ(g.envelope[0].quantile, "q95");
  EXPECT_EQ(g.envelope[0].probability, 0.95);
  EXPECT_EQ(g.envelope[0].tolerance, 0.04);
  EXPECT_EQ(g.envelope[1].quantile, "q05");
  EXPECT_EQ(g.envelope[2].quantity, "time_s");
  EXPECT_TRUE(g.has_ab());
  EXPECT_EQ(g.reference, "A");
  EXPECT_EQ(g.candidate, "B");
  EXPECT_THAT(study.resolved_yaml, HasSubstr("q95: 0.04"));
}

// Envelope tolerances are directional unless a quantity's map says two_sided: true (recorded in
// the resolved study either way); "worse" is measured against the study's own success bounds.
TEST(GateSpecTest, TwoSidedPerQuantityAndBoundsFromTheStudy) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(StudyText("plan: {target_z_m: 0.2}\n"
                                     "success: {min_normal_speed_mps: 0.25, max_normal_speed_mps: 1.0}\n"
                                     "gate:\n  envelope_tolerances:\n"
                                     "    u_mps: {two_sided: true, q05: 0.02, q95: 0.04}\n"
                                     "    w_mps: {q95: 0.05}\n"),
                                     "s.yaml", &study)));
  const GateSpec& g = study.gate;
  ASSERT_EQ(g.envelope.size(), 3u);
  EXPECT_TRUE(g.envelope[0].two_sided);
  EXPECT_TRUE(g.envelope[1].two_sided);
  EXPECT_FALSE(g.envelope[2].two_sided);
  EXPECT_EQ(g.bounds.min_normal_speed_mps, 0.25);
  EXPECT_EQ(g.bounds.max_normal_speed_mps, 1.0);
  EXPECT_EQ(g.bounds.target_z_m, 0.2);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("w_mps:\n      q95: 0.05\n      two_sided: false"));
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    u_mps: {q95: 0.1, two_sided: maybe}\n"),
              HasSubstr("gate.envelope_tolerances.u_mps.two_sided = maybe. Expected true or false"));
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    u_mps: {two_sided: true}\n"),
              HasSubstr("gate.envelope_tolerances.u_mps names no quantile"));
}

TEST(GateSpecTest, QuantileKeys) {
  double p = 0.0;
  EXPECT_TRUE(ParseQuantileKey("q01", &p));
  EXPECT_EQ(p, 0.01);
  EXPECT_TRUE(ParseQuantileKey("q99", &p));
  EXPECT_EQ(p, 0.99);
  for (const char* bad : {"q00", "q5", "q100", "p50", "q5a", ""}) EXPECT_FALSE(ParseQuantileKey(bad, &p)) << bad;
}

TEST(GateSpecTest, RejectsSignificanceOutOfRange) {
  EXPECT_THAT(LoadError("gate:\n  significance: 0\n"),
              HasSubstr("s.yaml:4: gate.significance = 0. Violated constraint: 0 < significance <= 0.5"));
}

TEST(GateSpecTest, RejectsNegativeDropAndFailureIncrease) {
  EXPECT_THAT(LoadError("gate:\n  max_success_rate_drop: -0.1\n"), HasSubstr("0 <= max_success_rate_drop < 1"));
  EXPECT_THAT(LoadError("gate:\n  max_solver_failure_increase: -1\n"), HasSubstr("max_solver_failure_increase >= 0"));
}

TEST(GateSpecTest, RejectsUnknownQuantityAndQuantile) {
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    speed: {q95: 0.1}\n"),
              HasSubstr("unknown key gate.envelope_tolerances.speed"));
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    u_mps: {q950: 0.1}\n"),
              HasSubstr("unknown key gate.envelope_tolerances.u_mps.q950. Expected a quantile q01 .. q99"));
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    u_mps: 0.1\n"),
              HasSubstr("gate.envelope_tolerances.u_mps is not a map of quantiles to tolerances"));
  EXPECT_THAT(LoadError("gate:\n  envelope_tolerances:\n    u_mps: {q95: -0.1}\n"),
              HasSubstr("gate.envelope_tolerances.u_mps.q95 = -0.1. Violated constraint: q95 >= 0"));
}

TEST(GateSpecTest, RejectsHalfAnAbPairUnknownNamesAndSelfComparison) {
  EXPECT_THAT(LoadError("gate:\n  candidate: B\n"),
              HasSubstr("gate.candidate is given without gate.reference. Expected both (A/B gating) or neither"));
  EXPECT_THAT(LoadError("gate:\n  reference: A\n  candidate: C\n"),
              HasSubstr("gate.candidate = C. Violated constraint: one of the study's controllers (A, B)"));
  EXPECT_THAT(LoadError("gate:\n  reference: A\n  candidate: A\n"),
              HasSubstr("gate.candidate = A. Violated constraint: candidate != reference"));
}

TEST(GateSpecTest, RejectsUnknownKey) {
  EXPECT_THAT(LoadError("gate:\n  alpha: 0.05\n"), HasSubstr("unknown key gate.alpha"));
}

}  // namespace
}  // namespace perch
