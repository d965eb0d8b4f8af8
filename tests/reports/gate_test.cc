// The gate: its decisions on synthetic records (McNemar threshold, margin, counts-only bound,
// envelope tolerances, solver failures), and `perch gate` end to end on the shipped
// configs/gate.yaml: the shipped controllers pass, degraded ones (gains cut, a feedforward term
// removed) fail, a change within noise passes, a corrupted, missing or mismatched baseline is bad
// input (exit 2), A/B gating works in one run, and the baseline does not depend on thread count.
#include "reports/gate.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/exit_codes.h"
#include "cli/gate_command.h"
#include "engine/mc_summary.h"

namespace perch {
namespace {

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
  spec.envelope.push_back({"u_mps", "q95", 0.95, 0.25});
  const VariantRecord base = Variant(100, 30);
  VariantRecord at_limit = base, beyond = base, no_contact = base;
  at_limit.envelope["u_mps"]["q95"] = 1.25;
  beyond.envelope["u_mps"]["q95"] = 0.74;
  no_contact.envelope.clear();
  EXPECT_FALSE(Find(Compare(spec, base, at_limit), "u_mps q95").regressed);
  EXPECT_TRUE(Find(Compare(spec, base, beyond), "u_mps q95").regressed);
  EXPECT_TRUE(Find(Compare(spec, base, no_contact), "u_mps q95").regressed);
  EXPECT_FALSE(Find(Compare(spec, no_contact, base), "u_mps q95").regressed);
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
  EXPECT_THAT(text, HasSubstr("gate: FAILED: 1 of 2 checks regressed"));
  EXPECT_EQ(report.ToJson()["checks"][0]["regressed"], true);
}

TEST(GateDecisionTest, EnvelopeQuantityNamesAgreeWithTheSummary) {
  ASSERT_EQ(GateEnvelopeQuantities().size(), kEnvelopeQuantityCount);
  for (std::size_t q = 0; q < kEnvelopeQuantityCount; ++q) {
    EXPECT_EQ(GateEnvelopeQuantities()[q], ToString(EnvelopeQuantity(q)));
  }
}

TEST(GateDecisionTest, BaselineMustHoldTheStudysVariantsAndQuantiles) {
  GateRecord baseline, current;
  baseline.variants.push_back(Variant(10, 3));
  current.variants.push_back(Variant(10, 3));
  GateSpec spec;
  std::string error;
  EXPECT_TRUE(CheckComparable(spec, baseline, current, "b.json", &error)) << error;
  current.variants[0].name = "W";
  EXPECT_FALSE(CheckComparable(spec, baseline, current, "b.json", &error));
  EXPECT_THAT(error, HasSubstr("b.json: the baseline has no variant W (it holds V)"));
  current.variants.push_back(Variant(10, 3));  // W and V
  EXPECT_FALSE(CheckComparable(spec, baseline, current, "b.json", &error));
  baseline.variants.push_back(Variant(10, 3));
  baseline.variants[1].name = "Gone";
  current.variants[0].name = "V";
  current.variants.pop_back();
  EXPECT_FALSE(CheckComparable(spec, baseline, current, "b.json", &error));
  EXPECT_THAT(error, HasSubstr("holds variant Gone, which the study no longer has"));
  baseline.variants.pop_back();
  spec.envelope.push_back({"w_mps", "q50", 0.5, 0.1});
  EXPECT_FALSE(CheckComparable(spec, baseline, current, "b.json", &error));
  EXPECT_THAT(error, HasSubstr("the baseline holds no w_mps q50 for variant V"));
}

// ---- perch gate end to end on configs/gate.yaml -------------------------------------------------

const std::string kShippedControllers =
    "controllers:\n  - name: GTC\n    type: gtc\n  - name: Mod\n    type: mod\n";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class GateCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: CTest runs each test as its own process, in parallel.
    dir_ = (std::filesystem::temp_directory_path() / ("perch_gate_test_" + std::to_string(getpid()))).string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    shipped_ = ReadText(PERCH_SOURCE_DIR "/configs/gate.yaml");
    ASSERT_NE(shipped_.find(kShippedControllers), std::string::npos);
    GateArguments args;
    args.config = PERCH_SOURCE_DIR "/configs/gate.yaml";
    args.update_baseline = dir_ + "/baseline.json";
    std::ostringstream out, err;
    ASSERT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << err.str();
    args.update_baseline = dir_ + "/counts.json";
    args.counts_only = true;
    ASSERT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << err.str();
  }

  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  // configs/gate.yaml with its text `from` replaced by `to`, written to a file of its own.
  static std::string StudyWith(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = shipped_;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = dir_ + "/" + name + ".yaml";
    std::ofstream(path) << text;
    return path;
  }
  // The same options added to both shipped variants.
  static std::string StudyWithOptions(const std::string& name, const std::string& options) {
    return StudyWith(name, kShippedControllers,
                     "controllers:\n  - name: GTC\n    type: gtc\n" + options + "  - name: Mod\n    type: mod\n" +
                         options);
  }

  struct Result {
    int exit_code;
    std::string out, err;
  };
  static Result Gate(const std::string& config, const std::string& baseline = "baseline.json") {
    GateArguments args;
    args.config = config;
    if (!baseline.empty()) args.baseline = dir_ + "/" + baseline;
    args.threads = 2;
    std::ostringstream out, err;
    const int code = RunGate(args, "test", nullptr, out, err);
    return {code, out.str(), err.str()};
  }

  static std::string dir_;
  static std::string shipped_;
};
std::string GateCommandTest::dir_;
std::string GateCommandTest::shipped_;

TEST_F(GateCommandTest, ShippedControllersPass) {
  const Result r = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml");
  EXPECT_EQ(r.exit_code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("gate: PASSED: all 24 checks within bounds"));
  EXPECT_THAT(r.out, HasSubstr("McNemar one-sided p = 1 (lost 0, gained 0)"));
  EXPECT_THAT(r.out, Not(HasSubstr("GTC (changed)")));
}

TEST_F(GateCommandTest, ShippedBaselineFileMatchesTheShippedControllers) {
  GateArguments args;
  args.config = PERCH_SOURCE_DIR "/configs/gate.yaml";
  args.baseline = PERCH_SOURCE_DIR "/configs/baselines/gate.json";
  std::ostringstream out, err;
  EXPECT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << out.str() << err.str();
}

TEST_F(GateCommandTest, GainsCutFail) {
  // k_p and k_v halved in both variants.
  const Result r = Gate(StudyWithOptions("gains_cut", "    position_gain_Npm: 2.9375\n    velocity_gain_Nspm: 1.175\n"));
  EXPECT_EQ(r.exit_code, kExitCheckFailed) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: GTC (changed) success rate: "));
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: Mod (changed) success rate: "));
  EXPECT_THAT(r.out, HasSubstr("gate: FAILED"));
}

TEST_F(GateCommandTest, FeedforwardRemovedFails) {
  const Result r = Gate(StudyWithOptions("no_feedforward", "    acceleration_feedforward: false\n"));
  EXPECT_EQ(r.exit_code, kExitCheckFailed) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: GTC (changed) success rate: "));
  EXPECT_THAT(r.out, HasSubstr("-> 0.0000 (0/2000)"));  // no success at all without m a_d
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: GTC (changed) u_mps q50"));
}

TEST_F(GateCommandTest, ChangeWithinNoisePasses) {
  // k_p + 1 % and k_theta + 1 %: a few samples change outcome, in both directions.
  const Result r =
      Gate(StudyWithOptions("within_noise", "    position_gain_Npm: 5.93\n    pitch_gain_Nmprad: 0.4545\n"));
  EXPECT_EQ(r.exit_code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("GTC (changed)"));
}

TEST_F(GateCommandTest, CountsOnlyBaselineCatchesTheDegradedControllerAndPassesTheShippedOne) {
  EXPECT_EQ(Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "counts.json").exit_code, kExitSuccess);
  const Result r = Gate(StudyWithOptions("gains_cut_counts", "    position_gain_Npm: 2.9375\n    velocity_gain_Nspm: 1.175\n"),
                        "counts.json");
  EXPECT_EQ(r.exit_code, kExitCheckFailed) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("counts only: two-proportion lower bound"));
  EXPECT_THAT(r.out, HasSubstr("REGRESSED: Mod (changed) success rate"));
}

TEST_F(GateCommandTest, CorruptedBaselineIsBadInputThatSaysSo) {
  std::string text = ReadText(dir_ + "/baseline.json");
  const std::size_t at = text.find("\"successes\": ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 14, "1");  // 294 -> 1294
  std::ofstream(dir_ + "/corrupted.json") << text;
  const Result r = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "corrupted.json");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("perch gate: bad baseline: " + dir_ + "/corrupted.json: checksum mismatch"));
  std::ofstream(dir_ + "/truncated.json") << text.substr(0, text.size() / 2);
  const Result t = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "truncated.json");
  EXPECT_EQ(t.exit_code, kExitBadInput);
  EXPECT_THAT(t.err, HasSubstr("not JSON"));
}

TEST_F(GateCommandTest, MissingBaselineIsBadInput) {
  const Result r = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "nonexistent.json");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("cannot open the baseline for reading"));
}

TEST_F(GateCommandTest, BaselineOfAnotherSampleSetIsBadInputThatSaysWhatDiffers) {
  const Result seed = Gate(StudyWith("other_seed", "seed: 20261212", "seed: 7"));
  EXPECT_EQ(seed.exit_code, kExitBadInput);
  EXPECT_THAT(seed.err, HasSubstr("the baseline was made for a different sample set"));
  EXPECT_THAT(seed.err, HasSubstr("seed 20261212 in the baseline, 7 in the study"));
  const Result n = Gate(StudyWith("other_n", "samples: 2000", "samples: 1999"));
  EXPECT_EQ(n.exit_code, kExitBadInput);
  EXPECT_THAT(n.err, HasSubstr("N = 2000 samples in the baseline, 1999 in the study"));
  const Result perturbation =
      Gate(StudyWith("other_perturbation", "z0_m: !Uniform {min: -0.03, max: 0.03}", "z0_m: !Uniform {min: -0.03, max: 0.04}"));
  EXPECT_EQ(perturbation.exit_code, kExitBadInput);
  EXPECT_THAT(perturbation.err, HasSubstr("sections that differ: monte_carlo"));
  const Result vehicle = Gate(StudyWith("other_vehicle", "mass_kg: 0.235", "mass_kg: 0.24"));
  EXPECT_EQ(vehicle.exit_code, kExitBadInput);
  EXPECT_THAT(vehicle.err, HasSubstr("sections that differ: vehicle"));
}

TEST_F(GateCommandTest, RenamedVariantIsBadInput) {
  const Result r = Gate(StudyWith("renamed", "name: Mod\n", "name: Mod2\n"));
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("the baseline has no variant Mod2"));
}

TEST_F(GateCommandTest, AbGatingInOneRunWithoutBaseline) {
  const std::string degraded = StudyWith(
      "ab_degraded", kShippedControllers,
      kShippedControllers + "  - name: GTC-soft\n    type: gtc\n    position_gain_Npm: 2.9375\n"
                            "    velocity_gain_Nspm: 1.175\n"
                            "  - name: GTC-copy\n    type: gtc\n");
  std::string text = ReadText(degraded);
  std::ofstream(dir_ + "/ab_fail.yaml") << text << "  reference: GTC\n  candidate: GTC-soft\n";
  std::ofstream(dir_ + "/ab_pass.yaml") << text << "  reference: GTC\n  candidate: GTC-copy\n";
  const Result fail = Gate(dir_ + "/ab_fail.yaml", "");
  EXPECT_EQ(fail.exit_code, kExitCheckFailed) << fail.out << fail.err;
  EXPECT_THAT(fail.out, HasSubstr("REGRESSED: GTC-soft vs GTC success rate: "));
  const Result pass = Gate(dir_ + "/ab_pass.yaml", "");
  EXPECT_EQ(pass.exit_code, kExitSuccess) << pass.out << pass.err;
  EXPECT_THAT(pass.out, HasSubstr("GTC-copy vs GTC"));
}

TEST_F(GateCommandTest, NothingToCompareAndConflictingOptionsAreBadInput) {
  const Result r = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("nothing to compare"));
  GateArguments args;
  args.config = PERCH_SOURCE_DIR "/configs/gate.yaml";
  args.baseline = "a.json";
  args.update_baseline = "b.json";
  std::ostringstream out, err;
  EXPECT_EQ(RunGate(args, "test", nullptr, out, err), kExitBadInput);
}

TEST_F(GateCommandTest, BaselineIsTheSameForAnyThreadCount) {
  GateArguments args;
  args.config = PERCH_SOURCE_DIR "/configs/gate.yaml";
  std::ostringstream out, err;
  args.threads = 1;
  args.update_baseline = dir_ + "/one_thread.json";
  ASSERT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << err.str();
  args.threads = 2;
  args.update_baseline = dir_ + "/two_threads.json";
  ASSERT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << err.str();
  EXPECT_EQ(ReadText(dir_ + "/one_thread.json"), ReadText(dir_ + "/two_threads.json"));
}

}  // namespace
}  // namespace perch
