// Importance sampling of a failure probability against plain Monte Carlo on the same study, where
// both are affordable.
#include "engine/rare_event.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "engine/core/text_file.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

// rare_mod.yaml as it ships, or with Mod carrying the disturbance observer (a law with memory).
Study LoadRareMod(bool observer) {
  const std::string path = std::string(PERCH_SOURCE_DIR) + "/configs/rare_mod.yaml";
  Study study;
  if (!observer) {
    EXPECT_TRUE(IsOk(LoadStudyFromFile(path, &study)));
    return study;
  }
  std::ifstream file(path);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string entry = "    type: mod\n";
  EXPECT_NE(text.find(entry), std::string::npos);
  text.replace(text.find(entry), entry.size(), entry + "    disturbance_observer_radps: 20\n");
  EXPECT_TRUE(IsOk(LoadStudyFromText(text, path, &study)));
  EXPECT_FALSE(study.controllers[static_cast<std::size_t>(study.FindController("Mod"))].controller->States().empty());
  return study;
}

class RareEventTest : public ::testing::TestWithParam<bool> {};

TEST_P(RareEventTest, ImportanceEstimateAgreesWithPlainMonteCarlo) {
  const Study study = LoadRareMod(GetParam());
  Status status;
  RareOptions options;
  options.samples = 1500;
  options.check_samples = 8000;
  RareResult r;
  ASSERT_TRUE(IsOk(status = EstimateRareFailure(study, static_cast<std::size_t>(study.FindController("Mod")), options, &r)));
  ASSERT_FALSE(r.design_points.empty());
  // Mod fails in about 0.05 % of this study's samples (3998 of 4000 pass in `perch mc`). The two
  // 95 % intervals must overlap, and the
  // importance estimate must lie within 4 of its standard errors of the plain estimate.
  const double plain = static_cast<double>(r.plain_failures) / r.plain_samples;
  EXPECT_LT(r.importance.lower, r.plain_upper);
  EXPECT_GT(r.importance.upper, r.plain_lower);
  EXPECT_NEAR(r.importance.probability, plain, 4 * r.importance.standard_error + 4 * std::sqrt(plain / r.plain_samples));
  // The proposal puts failures in front of the estimator: far more failing samples than plain sampling would.
  EXPECT_GT(r.importance.hits, static_cast<std::int64_t>(4 * plain * options.samples));
}

INSTANTIATE_TEST_SUITE_P(ModWithAndWithoutMemory, RareEventTest, ::testing::Bool());

// Regression: with no failing draw the estimate printed the interval [0, 0] (a zero standard error).
// With rare_mod's errors narrowed to sigma 0.03 m/s and 4 mm, LQR never fails the height criterion
// and no design point exists, so every draw is nominal: the bound is Clopper-Pearson's for 0
// failures in all of them.
TEST(RareEventStandaloneTest, NoFailingDrawGivesTheZeroFailureBoundOfTheNominalDraws) {
  std::string text;
  ASSERT_TRUE(ReadWholeFile(std::string(PERCH_SOURCE_DIR) + "/configs/rare_mod.yaml", kStudyFileLimitBytes, &text));
  for (const auto& [wide, narrow] : {std::pair<std::string, std::string>{"stddev: 0.08}", "stddev: 0.03}"},
                                     std::pair<std::string, std::string>{"stddev: 0.01}", "stddev: 0.004}"}}) {
    for (std::size_t at = text.find(wide); at != std::string::npos; at = text.find(wide, at)) {
      text.replace(at, wide.size(), narrow);
    }
  }
  Study study;
  std::string error;
  Status status;
  ASSERT_TRUE(IsOk(LoadStudyFromText(text, "rare_narrow.yaml", &study)));
  RareOptions options;
  options.samples = 300;
  options.criterion = "height";
  std::uint64_t seen = 0;
  options.on_block = [&](std::uint64_t first, std::span<const Perturbation> p, std::span<const RunResult>) {
    EXPECT_EQ(first, seen);
    seen += p.size();
  };
  RareResult r;
  ASSERT_TRUE(IsOk(status = EstimateRareFailure(study, static_cast<std::size_t>(study.FindController("LQR")), options, &r)));
  EXPECT_EQ(seen, 300u);
  ASSERT_EQ(r.importance.hits, 0);
  EXPECT_TRUE(r.zero_failure_bound);
  EXPECT_EQ(r.nominal_draws, 300);
  EXPECT_EQ(r.importance.lower, 0.0);
  EXPECT_NEAR(r.importance.upper, 1.0 - std::pow(0.025, 1.0 / 300), 1e-12);
}

// With design points, only the nominal component's draws (about a0 of them) are plain samples.
TEST(RareEventStandaloneTest, CountsTheNominalComponentsDraws) {
  Study study;
  std::string error;
  Status status;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/rare_mod.yaml", &study)));
  RareOptions options;
  options.samples = 400;
  RareResult r;
  ASSERT_TRUE(IsOk(status = EstimateRareFailure(study, static_cast<std::size_t>(study.FindController("Mod")), options, &r)));
  ASSERT_FALSE(r.design_points.empty());
  EXPECT_EQ(r.nominal_fraction, options.nominal_fraction);
  EXPECT_GT(r.nominal_draws, 40);  // 80 expected; 5 binomial standard deviations below
  EXPECT_LT(r.nominal_draws, 120);
  EXPECT_LE(r.nominal_failures, r.importance.hits);
  for (const RareResult::DesignPoint& p : r.design_points) {
    for (std::size_t d = 0; d < p.shift.size(); ++d) EXPECT_EQ(p.shift[d], p.beta * p.direction[d]);
  }
}

TEST(RareEventStandaloneTest, RejectsAStudyWithoutPerturbationsAndAnUnknownCriterion) {
  Study study;
  std::string error;
  Status status;
  ASSERT_TRUE(IsOk(LoadStudyFromText("cases: [{name: A}]", "x.yaml", &study)));
  RareResult r;
  EXPECT_FALSE(IsOk(status = EstimateRareFailure(study, 0, {}, &r)));
  EXPECT_NE(status.message.find("monte_carlo.perturbations"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("x.yaml has none"), std::string::npos) << status.message;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/rare_mod.yaml", &study)));
  RareOptions options;
  options.criterion = "speed";
  EXPECT_FALSE(IsOk(status = EstimateRareFailure(study, 0, options, &r)));
  EXPECT_NE(status.message.find("--criterion speed"), std::string::npos) << status.message;
}

// Only fixed perturbations: nothing is random, so there is no probability to estimate. Refused
// before CVODES is asked for sensitivities to no parameter ("CVodeSensInit: NS <= 0 illegal").
TEST(RareEventStandaloneTest, RejectsAStudyWhosePerturbationsAreAllFixed) {
  Study study;
  std::string error;
  Status status;
  ASSERT_TRUE(IsOk(LoadStudyFromText("monte_carlo:\n  perturbations:\n    u0_mps: 0.1\n    z0_m: !Fixed {value: 0.01}\n",
                                     "fixed.yaml", &study)));
  RareResult r;
  EXPECT_FALSE(IsOk(status = EstimateRareFailure(study, 0, {}, &r)));
  EXPECT_EQ(status.message.find("CVODES"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("fixed.yaml: rare-failure estimation needs a random perturbation"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("only fixed ones (z0_m, u0_mps)"), std::string::npos) << status.message;
}

}  // namespace
}  // namespace perch
