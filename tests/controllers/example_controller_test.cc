// Runs the example user controller (tests/controllers/example_controller.cc) the way a user would:
// named by type in a study's YAML, its gains read from there, simulated and judged.
#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

// `text` with its first `from` replaced by `to`.
std::string Replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

constexpr const char* kStudy = R"(name: example
controllers:
  - name: PD
    type: example_pd
    pitch_gain_Nmprad: 0.8
    pitch_rate_gain_Nmsprad: 0.064
  - name: GTC
    type: gtc
cases:
  - name: nominal
)";

TEST(ExampleControllerTest, RunsFromAStudy) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kStudy, "example.yaml", &study)));
  ASSERT_EQ(study.controllers.size(), 2u);
  EXPECT_EQ(study.controllers[0].type, "example_pd");
  EXPECT_EQ(YAML::Load(study.resolved_yaml)["controllers"][0]["pitch_gain_Nmprad"].as<double>(), 0.8);

  Simulator simulator(study.simulation.solver);
  const RunResult result = RunOne(study, 0, study.cases[0].perturbation, 0, &simulator);
  ASSERT_EQ(result.outcome.kind, OutcomeKind::kContact) << result.outcome.message;
  // The law tracks the planned pitch but nothing else, so the attitude at contact is close to the
  // plan's pi/2 while speed and height drift with the motor lag (observed: theta - pi/2 = 0.027 rad,
  // q = -1.0 rad/s, t = T_est + 22 ms, U = 0.38 m/s, z = -2 cm). The bounds are the success
  // envelope's for the attitude (0.1 rad, 2 rad/s) and 50 ms on the contact time.
  EXPECT_NEAR(result.outcome.state[kPitch], std::numbers::pi / 2.0, 0.1);
  EXPECT_NEAR(result.outcome.state[kQ], 0.0, 2.0);
  EXPECT_NEAR(result.outcome.time_s, study.plan.duration_s(), 0.05);
}

TEST(ExampleControllerTest, ItsGainIsUsed) {
  // A softer pitch loop lands with a different attitude: the gain reaches the law.
  const std::string soft = Replaced(kStudy, "0.8\n", "0.2\n");
  Study stiff_study, soft_study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kStudy, "example.yaml", &stiff_study)));
  ASSERT_TRUE(IsOk(LoadStudyFromText(soft, "example.yaml", &soft_study)));
  Simulator simulator(stiff_study.simulation.solver);
  const RunResult stiff = RunOne(stiff_study, 0, {}, 0, &simulator);
  const RunResult weak = RunOne(soft_study, 0, {}, 0, &simulator);
  ASSERT_EQ(stiff.outcome.kind, OutcomeKind::kContact);
  ASSERT_EQ(weak.outcome.kind, OutcomeKind::kContact);
  // The weak loop tracks worse: its pitch error at contact is larger.
  const double half_pi = std::numbers::pi / 2.0;
  EXPECT_GT(std::abs(weak.outcome.state[kPitch] - half_pi), std::abs(stiff.outcome.state[kPitch] - half_pi));
}

TEST(ExampleControllerTest, RejectsAMistypedGain) {
  const std::string text = Replaced(kStudy, "pitch_gain_Nmprad", "pitch_gain");
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(text, "example.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("example.yaml:5: unknown key controllers[0].pitch_gain"));
}

TEST(ExampleControllerTest, RejectsANonPositiveGain) {
  const std::string text = Replaced(kStudy, "0.8\n", "0\n");
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(text, "example.yaml", &study), &error));
  EXPECT_THAT(error, HasSubstr("example.yaml:5: controllers[0].pitch_gain_Nmprad = 0. Violated constraint: "
                               "pitch_gain_Nmprad > 0"));
}

}  // namespace
}  // namespace perch
