// The `sweep:` section of a study (engine/study/section_readers.cc ReadSweep, engine/study/sweep_spec.h): what it
// accepts and one test per rejected input, asserting the message.
#include "engine/study/sweep_spec.h"

#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/sweeps/sweep_test_study.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

std::string LoadError(const std::string& sweep, const std::string& perturbations =
                                                    "    w0_mps: !Uniform {min: -0.05, max: 0.05}\n") {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(SweepTestYaml(sweep, perturbations), "s.yaml", &study), &error));
  return error;
}

TEST(SweepSpecTest, ReadsAxesAndKnobs) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: u0_mps, min: -0.1, max: 0.1, points: 9}\n    - {target: z0_m, min: -0.2, max: 0.2, "
      "points: 5}\n  inner_samples: 4\n  refinement_levels: 2\n  refine_halfwidth: 0.2\n");
  ASSERT_EQ(study.sweep.axes.size(), 2u);
  EXPECT_EQ(study.sweep.axes[0].target, PerturbationTarget::kU0);
  EXPECT_EQ(study.sweep.axes[1].target, PerturbationTarget::kZ0);
  EXPECT_EQ(study.sweep.axes[0].points, 9);
  EXPECT_EQ(study.sweep.axes[0].Value(0), -0.1);
  EXPECT_EQ(study.sweep.axes[0].Value(8), 0.1);  // the end point exactly, not min + 8 * step
  EXPECT_EQ(study.sweep.inner_samples, 4);
  EXPECT_EQ(study.sweep.refinement_levels, 2);
  EXPECT_EQ(study.sweep.refine_halfwidth, 0.2);
  EXPECT_NE(study.resolved_yaml.find("refine_halfwidth: 0.2"), std::string::npos) << study.resolved_yaml;
  EXPECT_TRUE(study.sweep.seed_with_sensitivities);  // the default
  EXPECT_NE(study.resolved_yaml.find("seed_with_sensitivities: true"), std::string::npos) << study.resolved_yaml;
}

TEST(SweepSpecTest, ReadsSeedSwitch) {
  const Study study = LoadSweepTestStudy(
      "  axes: [{target: u0_mps, min: -0.1, max: 0.1, points: 9}]\n  seed_with_sensitivities: false\n");
  EXPECT_FALSE(study.sweep.seed_with_sensitivities);
}

TEST(SweepSpecTest, RejectsNonBooleanSeedSwitch) {
  const std::string e =
      LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 5}]\n  seed_with_sensitivities: yes please\n");
  EXPECT_NE(e.find("sweep.seed_with_sensitivities = yes please. Expected true or false"), std::string::npos) << e;
}

TEST(SweepSpecTest, AbsentSectionMeansNoSweep) {
  Study study;
  std::string yaml = SweepTestYaml("");
  yaml = yaml.substr(0, yaml.find("sweep:"));
  ASSERT_TRUE(IsOk(LoadStudyFromText(yaml, "s.yaml", &study)));
  EXPECT_FALSE(study.sweep.enabled());
}

TEST(SweepSpecTest, RejectsUnknownKey) {
  EXPECT_NE(LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 5}]\n  refine_levels: 2\n")
                .find("refine_levels"),
            std::string::npos);
}

TEST(SweepSpecTest, RejectsSectionWithoutAxes) {
  const std::string e = LoadError("  inner_samples: 4\n");
  EXPECT_NE(e.find("sweep.axes is missing"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsUnknownAxisKey) {
  EXPECT_NE(LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 5, step: 2}]\n").find("step"),
            std::string::npos);
}

TEST(SweepSpecTest, RejectsUnknownTarget) {
  const std::string e = LoadError("  axes: [{target: speed, min: -1, max: 1, points: 5}]\n");
  EXPECT_NE(e.find("sweep.axes[0].target = speed"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsTargetTwice) {
  const std::string e = LoadError(
      "  axes: [{target: u0_mps, min: -1, max: 1, points: 5}, {target: u0_mps, min: -1, max: 1, points: 5}]\n");
  EXPECT_NE(e.find("used twice"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsThreeAxes) {
  const std::string e = LoadError(
      "  axes: [{target: u0_mps, max: 1, points: 5}, {target: z0_m, max: 1, points: 5}, "
      "{target: w0_mps, max: 1, points: 5}]\n");
  EXPECT_NE(e.find("Violated constraint: 1 or 2 axes"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsEmptyRange) {
  const std::string e = LoadError("  axes: [{target: u0_mps, min: 1, max: 1, points: 5}]\n");
  EXPECT_NE(e.find("Violated constraint: max > min"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsTooFewPoints) {
  const std::string e = LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 1}]\n  refinement_levels: 0\n");
  EXPECT_NE(e.find("2 <= points <= 4097"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsPointsThatTheCoarseGridDoesNotDivide) {
  const std::string e = LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 10}]\n  refinement_levels: 2\n");
  EXPECT_NE(e.find("divisible by 2^refinement_levels"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsInnerSamplesWithNothingLeftToDraw) {
  const std::string e = LoadError("  axes: [{target: w0_mps, min: -1, max: 1, points: 5}]\n  inner_samples: 8\n");
  EXPECT_NE(e.find("needs a random monte_carlo perturbation besides the swept targets"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsBadHalfwidth) {
  const std::string e =
      LoadError("  axes: [{target: u0_mps, min: -1, max: 1, points: 5}]\n  refine_halfwidth: 0\n");
  EXPECT_NE(e.find("0 < refine_halfwidth <= 0.5"), std::string::npos) << e;
}

// ---- Axes over a controller option (`controllers.<name>.<option>`) ----

TEST(SweepSpecTest, ReadsControllerOptionAxisWithTheConfiguredValue) {
  const Study study = LoadSweepTestStudy(
      "  axes:\n    - {target: controllers.Mod.position_gain_Npm, min: 2, max: 10, points: 5}\n"
      "    - {target: u0_mps, min: -0.1, max: 0.1, points: 5}\n");
  ASSERT_EQ(study.sweep.axes.size(), 2u);
  const SweepAxis& a = study.sweep.axes[0];
  EXPECT_TRUE(a.sets_controller_option());
  EXPECT_EQ(a.controller, "Mod");
  EXPECT_EQ(a.option, "position_gain_Npm");
  EXPECT_EQ(a.configured_value, 5.875);  // sweep_test_study.h's Mod
  EXPECT_EQ(a.TargetName(), "controllers.Mod.position_gain_Npm");
  EXPECT_FALSE(study.sweep.axes[1].sets_controller_option());
  EXPECT_TRUE(study.sweep.sets_controller_options());
  EXPECT_NE(study.resolved_yaml.find("target: controllers.Mod.position_gain_Npm"), std::string::npos)
      << study.resolved_yaml;
}

TEST(SweepSpecTest, RejectsControllerAxisOfAnUnknownController) {
  const std::string e = LoadError("  axes: [{target: controllers.LQR.position_gain_Npm, min: 1, max: 2, points: 5}]\n");
  EXPECT_NE(e.find("LQR is one of the study's controllers (GTC, Mod)"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsControllerAxisOfAnUnknownOption) {
  const std::string e = LoadError("  axes: [{target: controllers.Mod.gain_Npm, min: 1, max: 2, points: 5}]\n");
  EXPECT_NE(e.find("gain_Npm is a numeric option of Mod (position_gain_Npm, velocity_gain_Nspm"), std::string::npos)
      << e;
}

TEST(SweepSpecTest, RejectsControllerAxisOfANonNumericOption) {
  const std::string e = LoadError("  axes: [{target: controllers.Mod.mixer, min: 1, max: 2, points: 5}]\n");
  EXPECT_NE(e.find("mixer is a numeric option of Mod"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsControllerAxisWithoutAnOption) {
  const std::string e = LoadError("  axes: [{target: controllers.Mod, min: 1, max: 2, points: 5}]\n");
  EXPECT_NE(e.find("controllers.<controller name>.<option>"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsControllerAxisValueTheControllerRefuses) {
  // A gain < 0 at the first grid point: refused at load time, naming the value and the controller's rule.
  const std::string e = LoadError("  axes: [{target: controllers.GTC.pitch_gain_Nmprad, min: -1, max: 1, points: 5}]\n");
  EXPECT_NE(e.find("at grid value -1 (point 0): the controller refuses it"), std::string::npos) << e;
  EXPECT_NE(e.find("pitch_gain_Nmprad >= 0"), std::string::npos) << e;
}

TEST(SweepSpecTest, RejectsTheSameControllerOptionTwice) {
  const std::string e = LoadError(
      "  axes:\n    - {target: controllers.Mod.pitch_gain_Nmprad, min: 0.1, max: 1, points: 5}\n"
      "    - {target: controllers.Mod.pitch_gain_Nmprad, min: 0.1, max: 1, points: 5}\n");
  EXPECT_NE(e.find("sweep target controllers.Mod.pitch_gain_Nmprad is used twice"), std::string::npos) << e;
}

// inner_samples draws every monte_carlo perturbation when no axis is one: a gain axis leaves w0 random.
TEST(SweepSpecTest, ControllerAxisLeavesEveryPerturbationToTheInnerDesign) {
  const Study study = LoadSweepTestStudy(
      "  axes: [{target: controllers.Mod.position_gain_Npm, min: 2, max: 10, points: 5}]\n  inner_samples: 4\n");
  EXPECT_EQ(study.sweep.inner_samples, 4);
}

}  // namespace
}  // namespace perch
