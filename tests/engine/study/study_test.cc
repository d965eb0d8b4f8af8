// Tests for engine/study/study.h and its reader engine/study/study_reader.h: the paper's study file loads as
// documented; each rejected input is reported with the file, the 1-based line, the key path and
// the violated constraint; defaults appear in the resolved YAML; a study's closed loop and initial
// state carry its perturbation.
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace perch {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

std::string PaperCasesPath() { return std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml"; }

// The load error for `text` (as file "study.yaml"), or "" if it loads.
std::string LoadError(const std::string& text) {
  Study study;
  const Status loaded = LoadStudyFromText(text, "study.yaml", &study);
  if (loaded.ok()) return "";
  EXPECT_EQ(loaded.code, StatusCode::kBadInput);
  EXPECT_FALSE(loaded.message.empty());
  return loaded.message;
}

Study LoadOrDie(const std::string& text) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(text, "study.yaml", &study)));
  return study;
}

TEST(StudyTest, PaperCasesLoadWithSevenCasesAndFourControllers) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile(PaperCasesPath(), &study)));
  EXPECT_EQ(study.name, "paper_cases");
  EXPECT_EQ(study.source, PaperCasesPath());
  ASSERT_EQ(study.controllers.size(), 4u);  // the paper's two, and TVLQR by time and by position
  EXPECT_EQ(study.controllers[0].name, "GTC");
  EXPECT_EQ(study.controllers[0].type, "gtc");
  EXPECT_EQ(study.controllers[1].name, "Mod");
  EXPECT_EQ(study.controllers[1].type, "mod");
  EXPECT_EQ(study.controllers[2].type, "tvlqr");
  EXPECT_EQ(study.controllers[3].type, "tvlqr");
  EXPECT_EQ(study.FindController("Mod"), 1);
  EXPECT_EQ(study.FindController("PID"), -1);
  ASSERT_EQ(study.cases.size(), 7u);
  // Table 2 of the paper, as errors on the planned initial state.
  struct Expected { const char* name; PerturbationTarget target; double value; };
  const Expected table2[] = {
      {"Case0", PerturbationTarget::kU0, 0.0},   {"Case1", PerturbationTarget::kU0, 0.2},
      {"Case2", PerturbationTarget::kU0, -0.2},  {"Case3", PerturbationTarget::kW0, 0.2},
      {"Case4", PerturbationTarget::kW0, -0.2},  {"Case5", PerturbationTarget::kZ0, 0.02},
      {"Case6", PerturbationTarget::kZ0, -0.02},
  };
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(study.cases[i].name, table2[i].name);
    for (std::size_t t = 0; t < kPerturbationCount; ++t) {
      const double expected = t == static_cast<std::size_t>(table2[i].target) ? table2[i].value : 0.0;
      EXPECT_EQ(study.cases[i].perturbation[t], expected) << table2[i].name << " " << ToString(static_cast<PerturbationTarget>(t));
    }
  }
  EXPECT_EQ(study.vehicle.mass_kg, 0.235);
  EXPECT_EQ(study.plan_options.initial_speed_mps, 3.0);
  EXPECT_EQ(study.plan_options.pitch_profile, PitchProfile::kCubic);
  EXPECT_GT(study.plan.duration_s(), 0.0);  // the plan is built at load time
}

// An empty map; an empty file or `~` is refused (issue 14: a folder read as one; study_reader_test).
TEST(StudyTest, EmptyMapTakesEveryDefault) {
  const Study study = LoadOrDie("{}");
  EXPECT_EQ(study.name, "study");
  EXPECT_EQ(study.vehicle.mass_kg, VehicleParams{}.mass_kg);
  EXPECT_EQ(study.plan_options.time_scale, PlanOptions{}.time_scale);
  EXPECT_EQ(study.simulation.max_time_s, SimulationOptions{}.max_time_s);
  EXPECT_EQ(study.success.max_normal_speed_mps, SuccessCriteria{}.max_normal_speed_mps);
  // The paper's two variants are the default controllers.
  ASSERT_EQ(study.controllers.size(), 2u);
  EXPECT_EQ(study.controllers[0].name, "GTC");
  EXPECT_EQ(study.controllers[1].type, "mod");
  EXPECT_THAT(study.cases, IsEmpty());
}

TEST(StudyTest, MissingKeysTakeTheirDefaultsAndAppearInTheResolvedYaml) {
  const Study study = LoadOrDie("vehicle:\n  mass_kg: 0.3\n");
  EXPECT_EQ(study.vehicle.mass_kg, 0.3);
  EXPECT_EQ(study.vehicle.inertia_kgm2, 0.002);  // not given: the default
  const YAML::Node resolved = YAML::Load(study.resolved_yaml);
  EXPECT_EQ(resolved["vehicle"]["mass_kg"].as<double>(), 0.3);
  EXPECT_EQ(resolved["vehicle"]["inertia_kgm2"].as<double>(), 0.002);
  // Defaults as documented in the structs (compared with them, so a retuned default is not a
  // failure here).
  EXPECT_EQ(resolved["plan"]["time_scale"].as<double>(), PlanOptions{}.time_scale);
  EXPECT_EQ(resolved["plan"]["pitch_profile"].as<std::string>(), ToString(PlanOptions{}.pitch_profile));
  EXPECT_EQ(resolved["simulation"]["solver"]["method"].as<std::string>(), ToString(SolverOptions{}.method));
  EXPECT_EQ(resolved["simulation"]["solver"]["relative_tolerance"].as<double>(), SolverOptions{}.relative_tolerance);
  EXPECT_EQ(resolved["success"]["max_contact_time_s"].as<double>(), SuccessCriteria{}.max_contact_time_s);
  // The default controllers' gains are resolved too.
  ASSERT_TRUE(resolved["controllers"].IsSequence());
  EXPECT_EQ(resolved["controllers"][0]["name"].as<std::string>(), "GTC");
  EXPECT_TRUE(resolved["controllers"][0]["lag_compensation"].as<bool>());
  EXPECT_EQ(resolved["controllers"][1]["position_gain_Npm"].as<double>(), 8.46);
  // Every variant shows its attitude command and its mixer resolved (the paper's by default).
  EXPECT_EQ(resolved["controllers"][0]["pitch_command"].as<std::string>(), "thrust_direction");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(resolved["controllers"][i]["mixer"].as<std::string>(), "per_rotor_clip") << i;
  }
  // The resolved YAML is itself a valid study giving the same values.
  const Study again = LoadOrDie(study.resolved_yaml);
  EXPECT_EQ(again.vehicle.mass_kg, 0.3);
  EXPECT_EQ(again.resolved_yaml, study.resolved_yaml);
}

TEST(StudyTest, RejectsUnknownTopLevelKey) {
  EXPECT_THAT(LoadError("name: a\nvehicles:\n  mass_kg: 1\n"),
              AllOf(HasSubstr("study.yaml:2:"), HasSubstr("unknown key vehicles")));
}

TEST(StudyTest, RejectsUnknownNestedKey) {
  EXPECT_THAT(LoadError("vehicle:\n  mass_kg: 0.3\n  mas_kg: 0.3\n"),
              AllOf(HasSubstr("study.yaml:3:"), HasSubstr("unknown key vehicle.mas_kg"), HasSubstr("mass_kg")));
}

TEST(StudyTest, RejectsUnknownSolverKey) {
  EXPECT_THAT(LoadError("simulation:\n  solver:\n    rtol: 1e-6\n"),
              AllOf(HasSubstr("study.yaml:3:"), HasSubstr("unknown key simulation.solver.rtol")));
}

TEST(StudyTest, RejectsDuplicateKey) {
  EXPECT_THAT(LoadError("vehicle:\n  mass_kg: 0.3\n  mass_kg: 0.4\n"),
              AllOf(HasSubstr("study.yaml:3:"), HasSubstr("duplicate key vehicle.mass_kg"), HasSubstr("line 2")));
}

TEST(StudyTest, RejectsDuplicateTopLevelSection) {
  EXPECT_THAT(LoadError("plan:\n  time_scale: 2\nvehicle: {}\nplan:\n  time_scale: 3\n"),
              AllOf(HasSubstr("study.yaml:4:"), HasSubstr("duplicate key plan"), HasSubstr("line 1")));
}

TEST(StudyTest, RejectsWrongType) {
  EXPECT_THAT(LoadError("vehicle:\n  mass_kg: heavy\n"),
              HasSubstr("study.yaml:2: vehicle.mass_kg = heavy. Expected a number"));
}

TEST(StudyTest, RejectsNotANumber) {
  EXPECT_THAT(LoadError("vehicle:\n  inertia_kgm2: .nan\n"),
              HasSubstr("study.yaml:2: vehicle.inertia_kgm2 = .nan. Violated constraint: a finite number"));
}

TEST(StudyTest, RejectsInfinity) {
  EXPECT_THAT(LoadError("name: x\nplan:\n  wall_x_m: .inf\n"),
              HasSubstr("study.yaml:3: plan.wall_x_m = .inf. Violated constraint: a finite number"));
}

TEST(StudyTest, RejectsOutOfRangeValue) {
  EXPECT_THAT(LoadError("name: x\nvehicle:\n  inertia_kgm2: 0.002\n  mass_kg: -1\n"),
              HasSubstr("study.yaml:4: vehicle.mass_kg = -1. Violated constraint: mass_kg > 0"));
}

TEST(StudyTest, RejectsOutOfRangeSolverOption) {
  EXPECT_THAT(LoadError("simulation:\n  solver:\n    method: bdf\n    max_order: 7\n"),
              HasSubstr("study.yaml:4: solver.max_order = 7. Violated constraint: 0 <= max_order <= 5 for bdf"));
}

TEST(StudyTest, RejectsOutOfRangeSuccessCriterion) {
  EXPECT_THAT(LoadError("success:\n  height_tolerance_m: 0\n"),
              HasSubstr("study.yaml:2: success.height_tolerance_m = 0. Violated constraint: height_tolerance_m > 0"));
}

TEST(StudyTest, RejectsUnknownControllerType) {
  EXPECT_THAT(LoadError("controllers:\n  - name: GTC\n    type: gtc\n  - name: PID\n    type: pid\n"),
              AllOf(HasSubstr("study.yaml:5: controllers[1].type = pid. Violated constraint: one of"),
                    HasSubstr("gtc"), HasSubstr("mod")));
}

TEST(StudyTest, RejectsUnknownControllerOption) {
  EXPECT_THAT(LoadError("controllers:\n  - name: GTC\n    type: gtc\n    kp: 3\n"),
              AllOf(HasSubstr("study.yaml:4:"), HasSubstr("unknown key controllers[0].kp"),
                    HasSubstr("position_gain_Npm")));
}

TEST(StudyTest, RejectsNegativeControllerGain) {
  EXPECT_THAT(LoadError("controllers:\n  - name: Mod\n    type: mod\n    pitch_gain_Nmprad: -0.45\n"),
              HasSubstr("study.yaml:4: controllers[0].pitch_gain_Nmprad = -0.45. Violated constraint: "
                        "pitch_gain_Nmprad >= 0"));
}

// Every type reads `mixer:` (TVLQR and the tracking laws alike), defaulting to the paper's
// per-rotor clip, and the loop of each entry uses its own.
TEST(StudyTest, EveryControllerTypeHasAMixer) {
  const Study study = LoadOrDie(
      "controllers:\n  - {name: G, type: gtc}\n  - {name: L, type: tvlqr, mixer: moment_first}\n"
      "  - {name: M, type: mod, mixer: per_rotor_clip}\n");
  ASSERT_EQ(study.controllers.size(), 3u);
  EXPECT_EQ(study.controllers[0].mixer, MixerKind::kPerRotorClip);
  EXPECT_EQ(study.controllers[1].mixer, MixerKind::kMomentFirst);
  EXPECT_EQ(study.controllers[2].mixer, MixerKind::kPerRotorClip);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(MakeClosedLoop(study, i, {}).mixer, study.controllers[i].mixer) << i;
  const YAML::Node resolved = YAML::Load(study.resolved_yaml);
  EXPECT_EQ(resolved["controllers"][1]["mixer"].as<std::string>(), "moment_first");
}

TEST(StudyTest, RejectsUnknownMixer) {
  EXPECT_THAT(LoadError("controllers:\n  - name: L\n    type: tvlqr\n    mixer: attitude_first\n"),
              AllOf(HasSubstr("study.yaml:4:"), HasSubstr("controllers[0].mixer"), HasSubstr("attitude_first"),
                    HasSubstr("per_rotor_clip"), HasSubstr("moment_first")));
}

// The plan's first command (m g, I thetaddot_d(0)) saturates a vehicle with little thrust margin:
// each entry's initial rotors then come from its own mixer. With max_thrust_ratio 1.3 the nose
// pair would need more than F_max (checked below, so the test cannot pass vacuously).
TEST(StudyTest, InitialRotorsGoThroughEachEntrysMixer) {
  const Study study = LoadOrDie(
      "vehicle: {max_thrust_ratio: 1.3}\n"
      "controllers:\n  - {name: C, type: gtc}\n  - {name: F, type: gtc, mixer: moment_first}\n");
  const ReferencePoint& start = study.plan.start();
  const ThrustMoment first{start.thrust_N, study.vehicle.inertia_kgm2 * start.pitch_accel_radps2};
  const RotorSpeeds clip = MixToRotorSpeeds(MixerKind::kPerRotorClip, study.vehicle, first);
  const RotorSpeeds shifted = MixToRotorSpeeds(MixerKind::kMomentFirst, study.vehicle, first);
  ASSERT_NE(clip[0], shifted[0]) << "the start must saturate for the test to mean anything";
  EXPECT_EQ(study.controllers[0].initial_rotors_radps, clip);
  EXPECT_EQ(study.controllers[1].initial_rotors_radps, shifted);
  EXPECT_EQ(MakeInitialState(study, 1, {})[kRotor1], shifted[0]);
}

// An entry's own initial_rotors (perch ablate's variants carry one) replaces simulation.initial_rotors
// for that entry alone, and is recorded only where it is given (the other entries resolve as before).
TEST(StudyTest, AnEntrysOwnInitialRotorsReplaceTheStudys) {
  const Study study = LoadOrDie("controllers:\n  - {name: C, type: gtc}\n  - {name: H, type: gtc, initial_rotors: hover}\n");
  ASSERT_EQ(study.simulation.initial_rotors, InitialRotors::kPlan);
  const RotorSpeeds plan = InitialRotorSpeeds(MixerKind::kPerRotorClip, study.vehicle, study.plan, InitialRotors::kPlan);
  const RotorSpeeds hover = InitialRotorSpeeds(MixerKind::kPerRotorClip, study.vehicle, study.plan, InitialRotors::kHover);
  ASSERT_NE(plan, hover) << "the plan's first command must differ from hover for the test to mean anything";
  EXPECT_FALSE(study.controllers[0].initial_rotors.has_value());
  EXPECT_EQ(study.controllers[0].initial_rotors_radps, plan);
  EXPECT_EQ(study.controllers[1].initial_rotors_radps, hover);
  const YAML::Node resolved = YAML::Load(study.resolved_yaml);
  EXPECT_FALSE(resolved["controllers"][0]["initial_rotors"]);
  EXPECT_EQ(resolved["controllers"][1]["initial_rotors"].as<std::string>(), "hover");
  EXPECT_THAT(LoadError("controllers:\n  - {name: C, type: gtc, initial_rotors: spinning}\n"),
              AllOf(HasSubstr("controllers[0].initial_rotors = spinning"), HasSubstr("one of hover, plan")));
}

// `ablation:` names one of the study's controllers; it is recorded when given.
TEST(StudyTest, ReadsTheAblationSection) {
  const Study study = LoadOrDie("controllers: [{name: G, type: gtc}]\nablation: {controller: G, factorial: true}\n");
  EXPECT_EQ(study.ablation.controller, "G");
  EXPECT_TRUE(study.ablation.factorial);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("ablation:\n  controller: G\n  factorial: true"));
  EXPECT_THAT(LoadError("controllers: [{name: G, type: gtc}]\nablation: {controller: Mod}\n"),
              HasSubstr("ablation.controller = Mod. Violated constraint: one of the study's controllers (G)"));
  EXPECT_THAT(LoadError("ablation: {factors: [mixer]}\n"), HasSubstr("factors"));
}

TEST(StudyTest, RejectsControllerWithoutType) {
  EXPECT_THAT(LoadError("controllers:\n  - name: GTC\n"),
              HasSubstr("study.yaml:2: controllers[0].type is missing or empty. Expected a controller type"));
}

TEST(StudyTest, RejectsEmptyControllerList) {
  EXPECT_THAT(LoadError("name: x\ncontrollers: []\n"),
              HasSubstr("study.yaml:2: controllers is empty. Expected at least one controller"));
}

TEST(StudyTest, RejectsDuplicateControllerName) {
  EXPECT_THAT(LoadError("controllers:\n  - name: A\n    type: gtc\n  - name: A\n    type: mod\n"),
              HasSubstr("study.yaml:4: controller name A is used twice"));
}

TEST(StudyTest, RejectsUnknownEnumValue) {
  EXPECT_THAT(LoadError("plan:\n  time_scale: 2\n  pitch_profile: spline\n"),
              HasSubstr("study.yaml:3: plan.pitch_profile = spline. Violated constraint: one of cubic, quintic"));
}

TEST(StudyTest, RejectsUnknownSolverMethod) {
  EXPECT_THAT(LoadError("simulation:\n  solver:\n    method: rk45\n"),
              HasSubstr("study.yaml:3: simulation.solver.method = rk45. Violated constraint: one of adams, bdf"));
}

TEST(StudyTest, RejectsCaseWithUnknownPerturbationKey) {
  EXPECT_THAT(LoadError("cases:\n  - name: Case0\n  - name: Case1\n    u0: 0.2\n"),
              AllOf(HasSubstr("study.yaml:4:"), HasSubstr("unknown key cases[1].u0"), HasSubstr("u0_mps")));
}

TEST(StudyTest, RejectsCaseWithoutName) {
  EXPECT_THAT(LoadError("cases:\n  - u0_mps: 0.2\n"),
              HasSubstr("study.yaml:2: cases[0].name is missing or empty. Expected a case name"));
}

TEST(StudyTest, RejectsDuplicateCaseName) {
  EXPECT_THAT(LoadError("cases:\n  - name: A\n  - name: A\n    z0_m: 0.1\n"),
              HasSubstr("study.yaml:3: case name A is used twice"));
}

TEST(StudyTest, RejectsAnInfeasiblePlan) {
  EXPECT_THAT(LoadError("name: slow\nplan:\n  initial_speed_mps: 1.0\n"),
              AllOf(HasSubstr("study.yaml:2: plan: the planned contact speed would be"),
                    HasSubstr("Violated constraint: contact speed > 0")));
}

TEST(StudyTest, ReportsYamlSyntaxErrorWithItsLine) {
  EXPECT_THAT(LoadError("name: x\nvehicle:\n  mass_kg: 0.2\n   inertia_kgm2: 0.002\n"),
              HasSubstr("study.yaml:4: YAML syntax error"));
}

TEST(StudyTest, ReportsMissingFile) {
  Study study;
  std::string error;
  const std::string path = std::string(PERCH_SOURCE_DIR) + "/configs/no_such_study.yaml";
  EXPECT_TRUE(IsBadInput(LoadStudyFromFile(path, &study), &error));
  EXPECT_THAT(error, HasSubstr(path + ": cannot open the study file for reading (No such file or directory)"));
}

TEST(StudyTest, FailedLoadLeavesTheStudyUntouched) {
  Study study = LoadOrDie("name: kept\n");
  std::string error;
  EXPECT_TRUE(IsBadInput(LoadStudyFromText("name: other\nvehicle:\n  mass_kg: -1\n", "study.yaml", &study), &error));
  EXPECT_EQ(study.name, "kept");
}

TEST(StudyTest, ClosedLoopAndInitialStateCarryThePerturbation) {
  const Study study = LoadOrDie(
      "plan:\n  wall_x_m: 2.0\n  mechanism_offset_m: 0.05\nsimulation:\n  floor_z_m: -3\n  initial_rotors: hover\n");
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kU0)] = 0.2;
  p[static_cast<std::size_t>(PerturbationTarget::kMass)] = 0.01;
  const ClosedLoop loop = MakeClosedLoop(study, 1, p);
  EXPECT_EQ(loop.plan, &study.plan);
  EXPECT_EQ(loop.controller, study.controllers[1].controller.get());
  EXPECT_EQ(loop.nominal.mass_kg, 0.235);  // the controller and mixer keep the nominal vehicle
  EXPECT_EQ(loop.plant.mass_kg, 0.235 + 0.01);
  EXPECT_EQ(loop.wall_x_m, 2.0);
  EXPECT_EQ(loop.mechanism_offset_m, 0.05);
  EXPECT_EQ(loop.floor_z_m, -3.0);
  const State s = MakeInitialState(study, 1, p);
  EXPECT_EQ(s[kU], 3.2);
  EXPECT_EQ(s[kX], study.plan.start().x_m);
  const double hover = std::sqrt(0.235 * 9.82 / 4.0 / 0.0015);  // initial_rotors: hover
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(s[kRotor1 + i], hover, 1e-12);
}

}  // namespace
}  // namespace perch
