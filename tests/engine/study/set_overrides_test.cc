// `--set KEY=VALUE` (engine/study/set_overrides.h) through the study loader: the value replaces the
// file's in the study and in its resolved form, a list's entry is named, the defaults are
// addressable, and every refusal names the argument (or, for a rule the new value breaks elsewhere,
// the resolved form it was read from).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr const char* kStudy = R"(name: set_test
controllers:
  - name: GTC
    type: gtc
  - name: Mod
    type: mod
    position_gain_Npm: 7
cases:
  - name: nominal
  - name: fast
    u0_mps: 0.2
monte_carlo:
  samples: 100
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
)";

Status Load(const std::string& text, std::vector<std::string> set, Study* study) {
  StudyOverrides overrides;
  overrides.set = std::move(set);
  return LoadStudyFromText(text, "study.yaml", study, overrides);
}

std::string Refusal(const std::string& text, std::vector<std::string> set) {
  Study study;
  const Status status = Load(text, std::move(set), &study);
  EXPECT_TRUE(IsBadInput(status));
  return status.message;
}

TEST(SetOverridesTest, ReplacesAValueInTheStudyAndInItsResolvedForm) {
  Study study;
  ASSERT_TRUE(IsOk(Load(kStudy, {"controllers.Mod.position_gain_Npm=9.1", "monte_carlo.samples=500",
                                  "cases.fast.u0_mps=0.25", "plan.time_scale=2.5"},
                        &study)));
  EXPECT_EQ(study.monte_carlo.samples, 500);
  EXPECT_EQ(study.cases[1].perturbation[static_cast<std::size_t>(PerturbationTarget::kU0)], 0.25);
  EXPECT_EQ(study.plan_options.time_scale, 2.5);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("    position_gain_Npm: 9.1\n"));
  EXPECT_THAT(study.resolved_yaml, HasSubstr("  samples: 500\n"));
  // The resolved form reads back to itself: a run's folder replays the override.
  Study again;
  ASSERT_TRUE(IsOk(LoadStudyFromText(study.resolved_yaml, "study.resolved.yaml", &again)));
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
  // Without the override the file's value stands.
  Study plain;
  ASSERT_TRUE(IsOk(Load(kStudy, {}, &plain)));
  EXPECT_NE(plain.resolved_yaml, study.resolved_yaml);
}

TEST(SetOverridesTest, TheLaterOfTwoWinsAndAMapValueIsReadAsTheFileWouldBe) {
  Study study;
  ASSERT_TRUE(IsOk(Load(kStudy, {"monte_carlo.samples=5", "monte_carlo.samples=7",
                                  "monte_carlo.perturbations.z0_m=!Normal {mean: 0, stddev: 0.01}"},
                        &study)));
  EXPECT_EQ(study.monte_carlo.samples, 7);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("z0_m:\n      distribution: normal\n"));
}

TEST(SetOverridesTest, TheDefaultControllersAreAddressedByName) {
  Study study;
  ASSERT_TRUE(IsOk(Load("name: defaults\n", {"controllers.Mod.position_gain_Npm=6"}, &study)));
  ASSERT_EQ(study.controllers.size(), 2u);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("    position_gain_Npm: 6\n"));
}

TEST(SetOverridesTest, EveryRefusalNamesTheArgument) {
  EXPECT_THAT(Refusal(kStudy, {"controllers.Mod.position_gain_Npm=-1"}),
              StartsWith("--set controllers.Mod.position_gain_Npm=-1: controllers[1].position_gain_Npm = -1. "
                         "Violated constraint: position_gain_Npm >= 0"));
  EXPECT_THAT(Refusal(kStudy, {"monte_carlo.samplez=3"}),
              StartsWith("--set monte_carlo.samplez=3: unknown key monte_carlo.samplez (known keys here: samples,"));
  EXPECT_THAT(Refusal(kStudy, {"controllers.Modd.position_gain_Npm=1"}),
              StartsWith("--set controllers.Modd.position_gain_Npm=1: controllers has no entry named Modd (its "
                         "entries: GTC, Mod)"));
  EXPECT_THAT(Refusal(kStudy, {"monte_carlo.samples"}), StartsWith("--set monte_carlo.samples: expected KEY=VALUE"));
  EXPECT_THAT(Refusal(kStudy, {"=3"}), StartsWith("--set =3: expected KEY=VALUE"));
  EXPECT_THAT(Refusal(kStudy, {"monte_carlo..samples=3"}), StartsWith("--set monte_carlo..samples=3: an empty key"));
  EXPECT_THAT(Refusal(kStudy, {"monte_carlo.samples=[1"}), StartsWith("--set monte_carlo.samples=[1: the value is not YAML"));
  EXPECT_THAT(Refusal(kStudy, {"name.first=x"}), StartsWith("--set name.first=x: name is the value set_test, which has no keys"));
  EXPECT_THAT(Refusal(kStudy, {"controllers=3"}), HasSubstr("controllers"));
  EXPECT_THAT(Refusal(kStudy, {"cases.fast=3"}), StartsWith("--set cases.fast=3: cases is a list: name a key of one of its entries"));
  EXPECT_THAT(Refusal(kStudy, {"monte_carlo.perturbations.u0_mps=!Uniform {min: 0.3, max: 0.1}"}),
              StartsWith("--set monte_carlo.perturbations.u0_mps=!Uniform {min: 0.3, max: 0.1}: "
                         "monte_carlo.perturbations.u0_mps: min = 0.3, max = 0.1"));
  // A list the reader walks itself (plugins:) names the argument too, not line 0 of the resolved form.
  EXPECT_THAT(Refusal(kStudy, {"plugins=[nothere.so]"}),
              StartsWith("--set plugins=[nothere.so]: plugins[0] = nothere.so: plugin "));
  EXPECT_THAT(Refusal(kStudy, {"vehicle.mass_kg=\"0.3\""}), StartsWith("--set vehicle.mass_kg=\"0.3\": vehicle.mass_kg = \"0.3\" (quoted"));
}

// A rule the new value breaks at another key is found where that key is: in the resolved form.
TEST(SetOverridesTest, ARuleBrokenElsewhereNamesTheResolvedForm) {
  // A sweep's refinement rule, checked at sweep.refinement_levels when --set replaces the axes.
  const std::string study = std::string(kStudy) + "sweep:\n  refinement_levels: 1\n  axes:\n"
                                                  "    - {target: u0_mps, min: -0.2, max: 0.2, points: 5}\n";
  Study plain;
  ASSERT_TRUE(IsOk(Load(study, {}, &plain)));
  const std::size_t at = plain.resolved_yaml.find("  refinement_levels: 1\n");
  ASSERT_NE(at, std::string::npos);
  const long line = 1 + std::count(plain.resolved_yaml.begin(), plain.resolved_yaml.begin() + at, '\n');
  EXPECT_THAT(Refusal(study, {"sweep.axes=[{target: u0_mps, min: -0.2, max: 0.2, points: 4}]"}),
              StartsWith("study.yaml (resolved, with --set):" + std::to_string(line) + ": sweep.refinement_levels = 1"));
}

TEST(SetOverridesTest, TheFilesTheStudyReadStayItsInputs) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "perch_set_overrides_test";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "cases.csv") << "name,u0_mps\nfrom_file,0.1\n";
  std::ofstream(folder / "study.yaml") << "name: files\ncases_file: cases.csv\n";
  Study study;
  StudyOverrides overrides;
  overrides.set = {"cases.from_file.u0_mps=0.15"};
  ASSERT_TRUE(IsOk(LoadStudyFromFile((folder / "study.yaml").string(), &study, overrides)));
  ASSERT_EQ(study.input_files.size(), 1u);
  EXPECT_EQ(study.input_files[0].key, "cases_file");
  EXPECT_EQ(study.cases[0].perturbation[static_cast<std::size_t>(PerturbationTarget::kU0)], 0.15);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace perch
