// The gate's decisions on synthetic records: McNemar threshold, margin, counts-only bound, envelope
// tolerances, solver failures, the table's wording and the baseline's fit to the study.
// tests/cli/gate_command_test.cc runs `perch gate` end to end.
#include "reports/gate/gate.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace perch {
namespace {

// A Status's message kept in *message (for the assertions' output and the message checks below) and its kind.
StatusCode Keep(const Status& status, std::string* message) {
  *message = status.message;
  return status.code;
}

using ::testing::HasSubstr;
using ::testing::Not;

// ---- decisions on synthetic records ------------------------------------------------------------

VariantRecord Variant(std::int64_t samples, std::int64_t successes) {
  VariantRecord v;
  v.name = "V";
  v.type = "gtc";
  v.samples = samples;
  v.successes = successes;
  v.contacts = samples;
  v.outcomes["contact"] = samples;
  v.success.assign(static_cast<std::size_t>(samples), 0);
  for (std::int64_t i = 0; i < successes; ++i) v.success[static_cast<std::size_t>(i)] = 1;
  v.envelope["u_mps"]["q95"] = 1.0;
  return v;
}

// `lost` of the baseline's successes fail now, and `gained` of its failures succeed.
VariantRecord Changed(const VariantRecord& base, std::int64_t lost, std::int64_t gained) {
  VariantRecord v = base;
  std::int64_t l = 0, g = 0;
  for (std::size_t i = 0; i < v.success.size(); ++i) {
    if (base.success[i] && l < lost) v.success[i] = 0, ++l;
    else if (!base.success[i] && g < gained) v.success[i] = 1, ++g;
  }
  v.successes = base.successes - lost + gained;
  return v;
}

GateCheck Find(const GateReport& report, const std::string& check) {
  for (const GateCheck& c : report.checks) {
    if (c.check == check) return c;
  }
  ADD_FAILURE() << "no check " << check;
  return GateCheck{};
}

GateReport Compare(const GateSpec& spec, const VariantRecord& base, const VariantRecord& current) {
  GateReport report;
  CompareCandidate(spec, base, current, &report);
  return report;
}

TEST(GateDecisionTest, PairedTestFailsOnlyBelowTheSignificanceLevel) {
  const GateSpec spec;  // significance 0.01
  const VariantRecord base = Variant(1000, 300);
  // Ten lost, none gained: P(X >= 10 | n = 10, 1/2) = 2^-10.
  const GateCheck ten = Find(Compare(spec, base, Changed(base, 10, 0)), "success rate");
  EXPECT_NEAR(ten.p_value, std::ldexp(1.0, -10), 1e-15);
  EXPECT_TRUE(ten.regressed);
  EXPECT_EQ(ten.newly_failing, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  // Five lost: p = 2^-5 = 0.031 > 0.01: within noise.
  const GateCheck five = Find(Compare(spec, base, Changed(base, 5, 0)), "success rate");
  EXPECT_NEAR(five.p_value, 1.0 / 32.0, 1e-15);
  EXPECT_FALSE(five.regressed);
  // Twelve lost and eight gained: P(X >= 12 | n = 20) = 0.2517.
  const GateCheck mixed = Find(Compare(spec, base, Changed(base, 12, 8)), "success rate");
  EXPECT_NEAR(mixed.p_value, 0.25172233581542969, 1e-12);
  EXPECT_FALSE(mixed.regressed);
  // Gains are never a regression.
  EXPECT_FALSE(Find(Compare(spec, base, Changed(base, 0, 50)), "success rate").regressed);
}

TEST(GateDecisionTest, PracticalMarginForgivesSmallSignificantDrops) {
  GateSpec spec;
  spec.max_success_rate_drop = 0.02;
  const VariantRecord base = Variant(1000, 300);
  EXPECT_FALSE(Find(Compare(spec, base, Changed(base, 20, 0)), "success rate").regressed);  // drop 0.02
  EXPECT_TRUE(Find(Compare(spec, base, Changed(base, 21, 0)), "success rate").regressed);   // drop 0.021
}

// A current run with no valid sample has no rate: its value is NaN (null in gate.json), its text
// says "no valid sample", and it still counts as a drop to 0 for the decision (issue 25 item 8).
TEST(GateDecisionTest, ARunWithNoValidSampleHasNoRateButStillRegresses) {
  const GateSpec spec;
  const VariantRecord base = Variant(200, 150);
  VariantRecord none = Changed(base, 150, 0);
  none.outcomes = {{"invalid_sample", 200}};
  none.contacts = 0;
  const GateCheck c = Find(Compare(spec, base, none), "success rate");
  EXPECT_THAT(c.current_text, HasSubstr("no valid sample"));
  EXPECT_THAT(c.current_text, Not(HasSubstr("0.0000")));
  EXPECT_TRUE(std::isnan(c.current_value));
  EXPECT_TRUE(c.regressed);
}

TEST(GateDecisionTest, CountsOnlyUsesTheTwoProportionLowerBound) {
  const GateSpec spec;
  VariantRecord base = Variant(2000, 600), same = base, big_drop = Changed(base, 100, 0);
  base.success.clear();  // a counts-only baseline
  const GateCheck unchanged = Find(Compare(spec, base, same), "success rate");
  EXPECT_FALSE(unchanged.regressed);
  EXPECT_LT(unchanged.bound, 0.0);
  EXPECT_THAT(unchanged.evidence_text, HasSubstr("two-proportion 99% lower bound on drop"));
  const GateCheck dropped = Find(Compare(spec, base, big_drop), "success rate");  // 0.30 -> 0.25
  EXPECT_TRUE(dropped.regressed);
  EXPECT_GT(dropped.bound, 0.0);
  EXPECT_LT(dropped.bound, 0.05);
  EXPECT_LT(dropped.p_value, 0.01);
  // Ten lost of 2000 is significant paired (p = 2^-10) but not from counts alone.
  EXPECT_FALSE(Find(Compare(spec, base, Changed(same, 10, 0)), "success rate").regressed);
}

TEST(GateDecisionTest, EnvelopeToleranceIsInclusiveAndMissingContactsFail) {
  GateSpec spec;
  spec.envelope.push_back({"u_mps", "q95", 0.95, 0.25, /*two_sided=*/true});
  const VariantRecord base = Variant(100, 30);
  VariantRecord at_limit = base, beyond = base, no_contact = base;
  at_limit.envelope["u_mps"]["q95"] = 1.25;
  beyond.envelope["u_mps"]["q95"] = 0.74;
  no_contact.envelope.clear();
  EXPECT_FALSE(Find(Compare(spec, base, at_limit), "u_mps q95").regressed);
  EXPECT_TRUE(Find(Compare(spec, base, beyond), "u_mps q95").regressed);  // two-sided: a move either way
  EXPECT_TRUE(Find(Compare(spec, base, no_contact), "u_mps q95").regressed);
  EXPECT_FALSE(Find(Compare(spec, no_contact, base), "u_mps q95").regressed);
}

// Issue 13, 2.5: a change that only improves robustness never fails the gate. Worse is toward (or
// past) the quantile's nearest success bound: for U the nearer of U_min 0.3 and U_max 1.2, for W,
// pitch - pi/2, q and z - target_z away from 0, for time later.
TEST(GateDecisionTest, EnvelopeChecksJudgeOnlyAMoveTowardTheNearestSuccessBound) {
  struct Row {
    std::string quantity;
    double before, better, worse;  // each moved by more than the tolerance 0.05
  };
  const double half_pi = std::acos(0.0);
  const Row rows[] = {
      {"u_mps", 1.10, 0.95, 1.16},  // near U_max: lower is better; up to U_max and past it worse
      {"u_mps", 0.40, 0.55, 0.34},  // near U_min: higher is better
      {"w_mps", -0.15, -0.05, -0.21},
      {"w_mps", 0.12, 0.02, 0.18},
      {"pitch_rad", half_pi + 0.09, half_pi + 0.01, half_pi + 0.15},
      {"pitch_rad", half_pi - 0.09, half_pi - 0.01, half_pi - 0.15},
      {"q_radps", -1.0, -0.5, -1.2},
      {"z_m", 0.08, 0.02, 0.14},
      {"time_s", 0.45, 0.38, 0.51},
  };
  for (const Row& row : rows) {
    GateSpec spec;
    spec.envelope.push_back({row.quantity, "q95", 0.95, 0.05});
    VariantRecord base = Variant(100, 30), better = base, worse = base;
    base.envelope[row.quantity]["q95"] = row.before;
    better.envelope[row.quantity]["q95"] = row.better;
    worse.envelope[row.quantity]["q95"] = row.worse;
    const std::string check = row.quantity + " q95";
    const GateCheck improved = Find(Compare(spec, base, better), check);
    EXPECT_FALSE(improved.regressed) << check << " " << row.before << " -> " << row.better;
    EXPECT_LT(improved.worsening, 0.0) << check;
    const GateCheck worsened = Find(Compare(spec, base, worse), check);
    EXPECT_TRUE(worsened.regressed) << check << " " << row.before << " -> " << row.worse;
    EXPECT_GT(worsened.worsening, 0.05) << check;
    EXPECT_THAT(worsened.allowed_text, HasSubstr("worse by <= 0.05"));
    // two_sided: true restores "either way".
    spec.envelope[0].two_sided = true;
    EXPECT_TRUE(Find(Compare(spec, base, better), check).regressed) << check;
  }
}

// Crossing the middle of the U band: the worsening is the fall in distance to the nearer bound,
// and the bounds are the study's success envelope.
TEST(GateDecisionTest, EnvelopeWorseningUsesTheStudysSuccessBounds) {
  EnvelopeBounds bounds;  // U in [0.3, 1.2]
  EXPECT_NEAR(EnvelopeWorsening(bounds, "u_mps", 0.5, 0.9), 0.2 - 0.3 + 0.0, 1e-12);  // margin 0.2 -> 0.3: better
  EXPECT_NEAR(EnvelopeWorsening(bounds, "u_mps", 0.7, 1.1), 0.4 - 0.1, 1e-12);  // margin 0.4 -> 0.1
  EXPECT_NEAR(EnvelopeWorsening(bounds, "u_mps", 1.1, 1.3), 0.1 - (-0.1), 1e-12);  // past U_max
  bounds.target_z_m = 0.5;
  EXPECT_NEAR(EnvelopeWorsening(bounds, "z_m", 0.45, 0.58), 0.08 - 0.05, 1e-12);
  EXPECT_EQ(EnvelopeWorseDirection(bounds, "u_mps"), "toward the nearer of U_min 0.3, U_max 1.2");
  EXPECT_EQ(EnvelopeWorseDirection(bounds, "time_s"), "later");
}

// The "(changed)" mark is for the text table; the JSON keeps the variant's name and a field.
TEST(GateDecisionTest, ChangedVariantIsAFieldInTheJsonNotPartOfTheName) {
  GateSpec spec;
  GateRecord baseline, current;
  baseline.variants.push_back(Variant(100, 30));
  current.variants.push_back(Variant(100, 30));
  baseline.variants[0].options_hash = "aaaa";
  current.variants[0].options_hash = "bbbb";
  GateReport report;
  CompareWithBaseline(spec, baseline, current, &report);
  const nlohmann::json json = report.ToJson();
  for (const nlohmann::json& check : json["checks"]) {
    EXPECT_EQ(check["variant"], "V");
    EXPECT_EQ(check["changed"], true);
  }
  EXPECT_THAT(report.ToText(), HasSubstr("V (changed)"));
  GateReport same;
  current.variants[0].options_hash = "aaaa";
  CompareWithBaseline(spec, baseline, current, &same);
  EXPECT_EQ(same.ToJson()["checks"][0]["changed"], false);
  EXPECT_THAT(same.ToText(), Not(HasSubstr("(changed)")));
}

// A paired p-value beyond double's range prints its log10 rather than 0.
TEST(GateDecisionTest, UnderflowingPairedPValuePrintsItsLog10) {
  const GateSpec spec;
  const VariantRecord base = Variant(2000, 2000);
  const GateCheck all_lost = Find(Compare(spec, base, Changed(base, 2000, 0)), "success rate");
  EXPECT_EQ(all_lost.p_value, 0.0);
  EXPECT_TRUE(all_lost.regressed);
  EXPECT_THAT(all_lost.evidence_text, HasSubstr("McNemar one-sided p < 1e-300 (log10 p = -602.1)"));
}

TEST(GateDecisionTest, SolverFailuresMayRiseOnlyByTheAllowance) {
  GateSpec spec;
  const VariantRecord base = Variant(100, 30);
  VariantRecord worse = base;
  worse.solver_failures = 1;
  EXPECT_TRUE(Find(Compare(spec, base, worse), "solver failures").regressed);
  spec.max_solver_failure_increase = 1;
  EXPECT_FALSE(Find(Compare(spec, base, worse), "solver failures").regressed);
}

TEST(GateDecisionTest, TableNamesWhatRegressedByHowMuchWithTheEvidence) {
  const VariantRecord base = Variant(1000, 300);
  GateReport report = Compare(GateSpec{}, base, Changed(base, 40, 2));
  EXPECT_FALSE(report.passed());
  const std::string text = report.ToText();
  EXPECT_THAT(text, HasSubstr("REGRESSED: V vs V success rate: 0.3000 (300/1000) -> 0.2620 (262/1000) (-0.0380"));
  EXPECT_THAT(text, HasSubstr("McNemar one-sided p = "));
  EXPECT_THAT(text, HasSubstr("(lost 40, gained 2)"));
  EXPECT_THAT(text, HasSubstr("gate: FAILED: 1 of 3 checks regressed"));
  EXPECT_EQ(report.ToJson()["checks"][0]["regressed"], true);
}

// Against a baseline the columns are baseline/current; an A/B comparison heads them reference/candidate
// (issue 26 item 10), each in a table of its own.
TEST(GateDecisionTest, TheAbTableHeadsItsColumnsReferenceAndCandidate) {
  GateSpec spec;
  GateRecord baseline, current;
  baseline.variants.push_back(Variant(100, 30));
  current.variants.push_back(Variant(100, 30));
  GateReport report;
  CompareWithBaseline(spec, baseline, current, &report);
  EXPECT_THAT(report.ToText(), HasSubstr("baseline"));
  EXPECT_THAT(report.ToText(), Not(HasSubstr("reference")));
  CompareCandidate(spec, baseline.variants[0], current.variants[0], &report);
  const std::string text = report.ToText();
  const std::size_t baseline_header = text.find("variant");
  const std::size_t ab_header = text.find("variant", baseline_header + 1);
  ASSERT_NE(ab_header, std::string::npos) << text;
  EXPECT_LT(text.find("baseline"), ab_header) << text;
  EXPECT_GT(text.find("reference"), ab_header) << text;
  EXPECT_GT(text.find("candidate"), ab_header) << text;
  EXPECT_GT(text.find("V vs V"), ab_header) << text;
}

TEST(GateDecisionTest, BaselineMustHoldTheStudysVariantsAndQuantiles) {
  GateRecord baseline, current;
  baseline.variants.push_back(Variant(10, 3));
  current.variants.push_back(Variant(10, 3));
  GateSpec spec;
  std::string error;
  EXPECT_EQ(Keep(CheckComparable(spec, baseline, current, "b.json"), &error), StatusCode::kOk) << error;
  current.variants[0].name = "W";
  EXPECT_EQ(Keep(CheckComparable(spec, baseline, current, "b.json"), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("b.json: the baseline has no variant W (it holds V)"));
  current.variants.push_back(Variant(10, 3));  // W and V
  EXPECT_EQ(Keep(CheckComparable(spec, baseline, current, "b.json"), &error), StatusCode::kBadInput);
  baseline.variants.push_back(Variant(10, 3));
  baseline.variants[1].name = "Gone";
  current.variants[0].name = "V";
  current.variants.pop_back();
  EXPECT_EQ(Keep(CheckComparable(spec, baseline, current, "b.json"), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("holds variant Gone, which the study no longer has"));
  baseline.variants.pop_back();
  spec.envelope.push_back({"w_mps", "q50", 0.5, 0.1});
  EXPECT_EQ(Keep(CheckComparable(spec, baseline, current, "b.json"), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("the baseline holds no w_mps q50 for variant V"));
}

}  // namespace
}  // namespace perch
