// `perch gate` end to end on the shipped configs/gate.yaml: the shipped controllers pass, degraded
// ones (gains cut, a feedforward term removed) fail, a change within noise passes, a corrupted,
// missing or mismatched baseline is bad input (exit 2), A/B gating works in one run, and the
// baseline does not depend on thread count.
#include "cli/gate_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"

namespace perch {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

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

  // The study with `from` replaced by `to` is bad input against the shipped baseline, saying `why`.
  static void ExpectBadInputAgainstTheBaseline(const std::string& name, const std::string& from, const std::string& to,
                                               const std::string& why) {
    const Result r = Gate(StudyWith(name, from, to));
    EXPECT_EQ(r.exit_code, kExitBadInput) << name;
    EXPECT_THAT(r.err, HasSubstr(why)) << name;
  }

  static std::string dir_;
  static std::string shipped_;
};
std::string GateCommandTest::dir_;
std::string GateCommandTest::shipped_;

TEST_F(GateCommandTest, ShippedControllersPass) {
  const Result r = Gate(PERCH_SOURCE_DIR "/configs/gate.yaml");
  EXPECT_EQ(r.exit_code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("gate: PASSED: all 26 checks within bounds"));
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
  const Result r = Gate(StudyWithOptions("gains_cut", "    position_gain_Npm: 4.23\n    velocity_gain_Nspm: 0.987\n"));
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
  // k_p + 1 %: a few samples change outcome (GTC lost 5, gained 2; Mod lost 6, one-sided p = 0.016).
  // (k_theta + 1 % is not noise: it loses 39 GTC samples and gains none.)
  const Result r = Gate(StudyWithOptions("within_noise", "    position_gain_Npm: 8.545\n"));
  EXPECT_EQ(r.exit_code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("GTC (changed)"));
}

// Issue 13, 2.5: stiffer GTC gains raised success (0.147 -> 0.159 under the defaults of the time)
// and moved every envelope quantile away from the success bounds or within tolerance, yet the gate
// failed 5 checks for moves the other way. Here GTC's pitch-rate gain 0.06 -> 0.065 raises success
// 0.7135 -> 0.8350 and moves u q95 0.077 m/s away from U_max. Only a move toward the nearest success bound counts now; two_sided: true restores the
// old judgement. The --report JSON names the variant without "(changed)" and says so in a field.
TEST_F(GateCommandTest, AChangeThatOnlyImprovesRobustnessPasses) {
  const std::string stiff_gtc = "controllers:\n  - name: GTC\n    type: gtc\n    pitch_rate_gain_Nmsprad: 0.065\n"
                                "  - name: Mod\n    type: mod\n";
  GateArguments args;
  args.config = StudyWith("stiff", kShippedControllers, stiff_gtc);
  args.baseline = PERCH_SOURCE_DIR "/configs/baselines/gate.json";
  args.report = dir_ + "/stiff_report.json";
  args.threads = 2;
  std::ostringstream out, err;
  EXPECT_EQ(RunGate(args, "test", nullptr, out, err), kExitSuccess) << out.str() << err.str();
  EXPECT_THAT(out.str(), HasSubstr("0.7135 (1427/2000)  0.8350 (1670/2000)"));
  EXPECT_THAT(out.str(), HasSubstr("gate: PASSED"));
  const nlohmann::json report = nlohmann::json::parse(ReadText(args.report));
  for (const nlohmann::json& check : report["checks"]) {
    EXPECT_THAT(check["variant"].get<std::string>(), Not(HasSubstr("(changed)")));
    EXPECT_EQ(check["changed"], check["variant"] == "GTC") << check.dump();
  }

  std::string text = ReadText(args.config);
  const std::string u_tolerances = "u_mps: {q05: 0.05, q50: 0.03, q95: 0.05}";
  ASSERT_NE(text.find(u_tolerances), std::string::npos);
  text.replace(text.find(u_tolerances), u_tolerances.size(), "u_mps: {q05: 0.05, q50: 0.03, q95: 0.05, two_sided: true}");
  args.config = dir_ + "/stiff_two_sided.yaml";
  std::ofstream(args.config) << text;
  args.report.clear();
  std::ostringstream out2, err2;
  EXPECT_EQ(RunGate(args, "test", nullptr, out2, err2), kExitCheckFailed) << out2.str() << err2.str();
  EXPECT_THAT(out2.str(), HasSubstr("REGRESSED: GTC (changed) u_mps q95"));
  EXPECT_THAT(out2.str(), HasSubstr("gate: FAILED: 1 of 26 checks regressed"));
}

TEST_F(GateCommandTest, CountsOnlyBaselineCatchesTheDegradedControllerAndPassesTheShippedOne) {
  EXPECT_EQ(Gate(PERCH_SOURCE_DIR "/configs/gate.yaml", "counts.json").exit_code, kExitSuccess);
  const Result r = Gate(StudyWithOptions("gains_cut_counts", "    position_gain_Npm: 4.23\n    velocity_gain_Nspm: 0.987\n"),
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
  ExpectBadInputAgainstTheBaseline("other_n", "samples: 2000", "samples: 1999",
                                   "N = 2000 samples in the baseline, 1999 in the study");
  ExpectBadInputAgainstTheBaseline("other_perturbation", "z0_m: !Uniform {min: -0.03, max: 0.03}",
                                   "z0_m: !Uniform {min: -0.03, max: 0.04}", "sections that differ: monte_carlo");
  ExpectBadInputAgainstTheBaseline("other_vehicle", "mass_kg: 0.235", "mass_kg: 0.24", "sections that differ: vehicle");
}

TEST_F(GateCommandTest, RenamedVariantIsBadInput) {
  ExpectBadInputAgainstTheBaseline("renamed", "name: Mod\n", "name: Mod2\n", "the baseline has no variant Mod2");
}

TEST_F(GateCommandTest, AbGatingInOneRunWithoutBaseline) {
  const std::string degraded = StudyWith(
      "ab_degraded", kShippedControllers,
      kShippedControllers + "  - name: GTC-soft\n    type: gtc\n    position_gain_Npm: 4.23\n"
                            "    velocity_gain_Nspm: 0.987\n"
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
