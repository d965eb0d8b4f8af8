// The sensitivity analysis (engine/sensitivity_analysis.h) and its text and JSON forms
// (reports/forms/sensitivity_report.h) on configs/paper_mc.yaml: the linearised envelope is the normal
// one (q05 and q95 1.645 standard deviations either side of the mean), the Monte Carlo side counts
// its contacts, every criterion has a unit worst-case direction over the perturbed parameters only,
// the printed and JSON forms hold every contact quantity, and a discrete flight computer is refused
// with the controller's name.
#include "engine/study/study_reader.h"
#include "reports/forms/sensitivity_report.h"
#include "tests/status_testing.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace perch {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

Study LoadOrDie(const std::string& path) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromFile(path, &study)));
  return study;
}

TEST(SensitivityReportTest, EnvelopesDirectionsAndTheirForms) {
  const Study study = LoadOrDie(PERCH_SOURCE_DIR "/configs/paper_mc.yaml");
  SensitivityAnalysisOptions options;
  options.mc_samples = 40;
  options.control.threads = 2;
  SensitivityAnalysis a;
  const Status status = AnalyzeSensitivity(study, 0, options, &a);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(a.sensitivity.controller, study.controllers[0].name);
  ASSERT_TRUE(a.has_monte_carlo);
  EXPECT_EQ(a.mc_samples, 40u);
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    const QuantityEnvelope& e = a.envelope[i];
    EXPECT_GT(e.linear_std, 0.0) << ToString(ContactQuantity(i));
    EXPECT_NEAR((e.linear_q95 - e.linear_mean) / e.linear_std, 1.6448536269514722, 1e-12);
    EXPECT_NEAR((e.linear_mean - e.linear_q05) / e.linear_std, 1.6448536269514722, 1e-12);
    EXPECT_GT(e.mc_contacts, 0u);
    EXPECT_LE(e.mc_contacts, 40u);
    EXPECT_LE(e.mc_q05, e.mc_q95);
  }
  ASSERT_EQ(a.worst_cases.size(), kCriterionCount);
  for (const WorstCaseDirection& w : a.worst_cases) {
    EXPECT_LE(w.margin_after_1_std, w.margin) << ToString(w.criterion);
    if (w.direction.empty()) continue;
    double norm = 0.0;
    for (const auto& [target, component] : w.direction) {
      norm += component * component;
      EXPECT_TRUE(target == PerturbationTarget::kU0 || target == PerturbationTarget::kW0 ||
                  target == PerturbationTarget::kZ0)
          << ToString(target) << " is not perturbed in the study";
    }
    EXPECT_NEAR(norm, 1.0, 1e-12) << ToString(w.criterion);
  }

  const std::string text = SensitivityText(a);
  EXPECT_THAT(text, StartsWith(study.controllers[0].name + ": nominal contact t = "));
  EXPECT_THAT(text, HasSubstr("linearised envelope (normal approximation) beside Monte Carlo (40 samples"));
  const nlohmann::json doc = SensitivityJson(study.name, {a});
  EXPECT_EQ(doc["study"], study.name);
  const nlohmann::json& entry = doc["controllers"][0];
  EXPECT_EQ(entry["jacobian"].size(), DefaultSensitivityParameters().size());
  EXPECT_EQ(entry["worst_case"].size(), kCriterionCount);
  for (std::size_t i = 0; i < kContactQuantityCount; ++i) {
    const std::string name = ToString(ContactQuantity(i));
    EXPECT_THAT(text, HasSubstr("  " + name + " "));
    EXPECT_TRUE(entry["envelope"].contains(name)) << name;
    EXPECT_TRUE(entry["jacobian"]["u0_mps"].contains(name)) << name;
    EXPECT_EQ(entry["envelope"][name]["mc_contacts"], a.envelope[i].mc_contacts);
  }
}

TEST(SensitivityReportTest, DiscreteFlightComputerIsRefusedWithTheControllersName) {
  const Study study = LoadOrDie(PERCH_SOURCE_DIR "/configs/wind_noise.yaml");
  const int k = study.FindController("GTC-500Hz");  // the study's 500 Hz flight computer
  ASSERT_GE(k, 0);
  SensitivityAnalysis a;
  const Status status = AnalyzeSensitivity(study, static_cast<std::size_t>(k), {}, &a);
  EXPECT_EQ(status.code, StatusCode::kFailure);
  EXPECT_THAT(status.message, StartsWith("GTC-500Hz: "));
  EXPECT_THAT(status.message, HasSubstr("discrete flight computer"));
}

}  // namespace
}  // namespace perch
