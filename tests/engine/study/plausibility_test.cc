// The plausibility checks of a perching quadrotor (issue 26, item 5): unit slips that leave every
// value valid are refused (pitch tolerance, initial pitch error) or warned about, naming the derived
// quantity and its value; every shipped config passes without a warning.
#include "engine/study/plausibility.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

Study Load(const std::string& yaml) {
  Study study;
  const Status loaded = LoadStudyFromText(yaml, "s.yaml", &study);
  EXPECT_TRUE(IsOk(loaded)) << yaml;
  return study;
}

std::string LoadError(const std::string& yaml) {
  Study study;
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText(yaml, "s.yaml", &study), &error)) << yaml;
  return error;
}

std::string AllWarnings(const std::string& yaml) {
  std::string all;
  for (const std::string& line : PlausibilityWarnings(Load(yaml))) all += line + "\n";
  return all;
}

TEST(PlausibilityTest, EveryShippedConfigAndTheDefaultStudyPassWithoutWarning) {
  EXPECT_THAT(AllWarnings("name: defaults\n"), IsEmpty());
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(PERCH_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    Study study;
    ASSERT_TRUE(IsOk(LoadStudyFromFile(entry.path().string(), &study))) << entry.path();
    EXPECT_THAT(PlausibilityWarnings(study), IsEmpty()) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// Issue 26: grams typed as kilograms. The plan becomes a 12.7 ms manoeuvre at beta_max 77,885 rad/s^2.
TEST(PlausibilityTest, MassInGramsWarnsOnTheRadiusOfGyrationAndTheManoeuvreTime) {
  const std::vector<std::string> lines = PlausibilityWarnings(Load("vehicle: {mass_kg: 235}\n"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[0], HasSubstr("radius of gyration sqrt(inertia_kgm2 / mass_kg) = "));
  EXPECT_THAT(lines[0], HasSubstr(" m = 0.039 x arm_length_m (0.075 m)"));
  EXPECT_THAT(lines[0], HasSubstr("(expected 0.25 to 2.5)"));
  EXPECT_THAT(lines[1], HasSubstr("the plan's manoeuvre time T_est = 12.7 ms (beta_max = 2 F_max L / I = 77885 rad/s^2)"));
  EXPECT_THAT(lines[1], HasSubstr("(expected T_est >= 50 ms)"));
}

TEST(PlausibilityTest, TheRadiusOfGyrationIsWarnedOnBothSides) {
  // sqrt(0.002 / 0.235) = 0.0923 m = 1.23 arm lengths: fine; 12.3 (inertia x 100) and 0.123 (x 1/100) not.
  // A large inertia pitches slowly: the plan needs a faster, higher start to be feasible.
  const std::string slow = "plan: {initial_speed_mps: 30}\nsimulation: {floor_z_m: -100}\n";
  EXPECT_THAT(AllWarnings("vehicle: {inertia_kgm2: 0.2}\n" + slow), HasSubstr("= 0.9225 m = 12.300 x arm_length_m"));
  EXPECT_THAT(AllWarnings("vehicle: {inertia_kgm2: 0.00002}\n"), HasSubstr("= 0.123 x arm_length_m"));
  // Just inside the band: 0.25 and 2.5 arm lengths (I = m (k L)^2 = 8.26e-5 and 8.26e-3 kg m^2).
  EXPECT_THAT(AllWarnings("vehicle: {inertia_kgm2: 0.0000827}\n"), Not(HasSubstr("radius of gyration")));
  EXPECT_THAT(AllWarnings("vehicle: {inertia_kgm2: 0.00826}\n" + slow), IsEmpty());
}

TEST(PlausibilityTest, InitialErrorsAsLargeAsTheApproachAreWarned) {
  const std::string x0 = AllWarnings("monte_carlo: {perturbations: {x0_m: !Uniform {min: -30, max: 30}}}\n");
  EXPECT_THAT(x0, HasSubstr("monte_carlo.perturbations.x0_m reaches [-30, 30] m: an error box as large as the "
                            "approach distance "));
  const std::string u0 = AllWarnings("monte_carlo: {perturbations: {u0_mps: !Uniform {min: -30, max: 30}}}\n");
  EXPECT_THAT(u0, HasSubstr("monte_carlo.perturbations.u0_mps reaches [-30, 30] m/s: as large as the planned initial "
                            "speed U0 = 3.0000 m/s"));
  // A normal reaches mean +- 3 stddev.
  EXPECT_THAT(AllWarnings("monte_carlo: {perturbations: {u0_mps: !Gaussian {mean: 0, stddev: 1}}}\n"),
              HasSubstr("u0_mps reaches [-3, 3] m/s"));
  EXPECT_THAT(AllWarnings("monte_carlo: {perturbations: {u0_mps: !Gaussian {mean: 0, stddev: 0.9}}}\n"), IsEmpty());
  EXPECT_THAT(AllWarnings("cases: [{name: far, z0_m: 50}]\n"), HasSubstr("case far z0_m reaches 50 m"));
  EXPECT_THAT(AllWarnings("sweep: {axes: [{target: u0_mps, min: -4, max: 4, points: 5}]}\n"),
              HasSubstr("sweep.axes[0] (u0_mps) reaches [-4, 4] m/s"));
}

TEST(PlausibilityTest, ReachIsTheSupportOrThreeStandardDeviations) {
  EXPECT_EQ(ReachOf(Distribution::Normal(1, 2)).lo, -5);
  EXPECT_EQ(ReachOf(Distribution::Normal(1, 2)).hi, 7);
  EXPECT_EQ(ReachOf(Distribution::TruncatedNormal(0, 1, -1, 5)).lo, -1);
  EXPECT_EQ(ReachOf(Distribution::TruncatedNormal(0, 1, -1, 5)).hi, 3);
  EXPECT_EQ(ReachOf(Distribution::Uniform(-4, 2)).Magnitude(), 4);
  EXPECT_EQ(ReachOf(Distribution::Fixed(-0.5)).Magnitude(), 0.5);
}

// Refusals: a tolerance that is no constraint, an initial pitch error beyond +-pi/2.
TEST(PlausibilityTest, APitchToleranceInDegreesIsRefused) {
  EXPECT_THAT(LoadError("success: {pitch_tolerance_rad: 6}\n"),
              HasSubstr("success.pitch_tolerance_rad = 6. Violated constraint: 0 < pitch_tolerance_rad < pi/2 (from "
                        "pi/2 on, a level vehicle passes: no constraint; degrees typed as radians?)"));
  EXPECT_THAT(LoadError("success: {pitch_tolerance_rad: 1.5707963267948966}\n"),
              HasSubstr("Violated constraint: 0 < pitch_tolerance_rad < pi/2"));
  Load("success: {pitch_tolerance_rad: 1.5}\n");
}

TEST(PlausibilityTest, AnInitialPitchErrorBeyondHalfPiIsRefused) {
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {pitch0_rad: !Uniform {min: -5, max: 5}}}\n"),
              HasSubstr("monte_carlo.perturbations.pitch0_rad = Uniform{min: -5, max: 5} reaches [-5, 5] rad. Violated "
                        "constraint: |pitch0_rad| < pi/2 (1.5708)"));
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {pitch0_rad: !Gaussian {mean: 0, stddev: 0.75}}}\n"),
              HasSubstr("reaches [-2.25, 2.25] rad. Violated constraint: |pitch0_rad| < pi/2"));
  EXPECT_THAT(LoadError("monte_carlo: {perturbations: {pitch0_rad: 1.6}}\n"), HasSubstr("reaches 1.6 rad"));
  EXPECT_THAT(LoadError("cases: [{name: tilted, pitch0_rad: -2}]\n"),
              HasSubstr("case tilted pitch0_rad = -2. Violated constraint: |pitch0_rad| < pi/2"));
  EXPECT_THAT(LoadError("sweep: {axes: [{target: pitch0_rad, min: 0, max: 2, points: 3}]}\n"),
              HasSubstr("sweep.axes[0] (pitch0_rad over [min, max]) = Uniform{min: 0, max: 2} reaches [0, 2] rad"));
  // Inside: a normal of stddev 0.5 reaches 1.5 rad.
  Load("monte_carlo: {perturbations: {pitch0_rad: !Gaussian {mean: 0, stddev: 0.5}}}\n");
  Load("monte_carlo: {perturbations: {pitch0_rad: !Uniform {min: -1.5, max: 1.5}}}\n");
  Load("cases: [{name: tilted, pitch0_rad: 1.5}]\n");
}

}  // namespace
}  // namespace perch
