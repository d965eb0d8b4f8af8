// ApplyOverrides: the overrides applied in memory give the study the loader gives with the same
// overrides (resolved text included), keep what the resolved form does not hold (the cases file's
// hash, a part of a run's resume identity), and refuse what the loader refuses.
#include "engine/study_overrides.h"

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/study/study_reader.h"

namespace perch {
namespace {

Study LoadOrDie(const std::string& path, const StudyOverrides& overrides = {}) {
  Study study;
  const Status loaded = LoadStudyFromFile(path, &study, overrides);
  EXPECT_TRUE(loaded.ok()) << loaded.message;
  return study;
}

TEST(StudyOverridesTest, InMemoryIsWhatTheLoaderGivesWithTheSameOverrides) {
  for (const char* name : {"paper_mc.yaml", "wind_noise.yaml", "rare_mod.yaml", "sweep_u0_z0.yaml"}) {
    const std::string path = std::string(PERCH_SOURCE_DIR) + "/configs/" + name;
    const StudyOverrides overrides{77, 5};
    const Study loaded = LoadOrDie(path, overrides);
    Study applied = LoadOrDie(path);
    ASSERT_TRUE(ApplyOverrides(overrides, &applied).ok()) << name;
    EXPECT_EQ(applied.resolved_yaml, loaded.resolved_yaml) << name;
    EXPECT_EQ(applied.monte_carlo.samples, 77) << name;
    EXPECT_EQ(applied.monte_carlo.seed, 5u) << name;
    EXPECT_EQ(applied.source, path) << name;
  }
}

TEST(StudyOverridesTest, NoOverridesLeaveTheStudyAsItIs) {
  const std::string path = std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml";
  Study study = LoadOrDie(path);
  const std::string before = study.resolved_yaml;
  ASSERT_TRUE(ApplyOverrides({}, &study).ok());
  EXPECT_EQ(study.resolved_yaml, before);
}

TEST(StudyOverridesTest, TheCasesFileHashIsKeptForTheResumeIdentity) {
  char pattern[] = "/tmp/perch_study_overrides.XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const std::filesystem::path dir = pattern;
  std::ofstream(dir / "s.yaml") << "controllers: [{name: GTC, type: gtc}]\ncases_file: cases.csv\n";
  std::ofstream(dir / "cases.csv") << "name,u0_mps\nA,0.1\n";
  Study study = LoadOrDie((dir / "s.yaml").string());
  ASSERT_EQ(study.input_files.size(), 1u);
  const InputFile before = study.input_files[0];
  StudyOverrides overrides;
  overrides.seed = 9;
  ASSERT_TRUE(ApplyOverrides(overrides, &study).ok());
  ASSERT_EQ(study.input_files.size(), 1u);
  EXPECT_EQ(study.input_files[0].hash, before.hash);
  EXPECT_EQ(study.input_files[0].path, "cases.csv");
  EXPECT_EQ(study.cases.size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(StudyOverridesTest, ARefusedValueIsBadInputAndLeavesTheStudyUnchanged) {
  const std::string path = std::string(PERCH_SOURCE_DIR) + "/configs/paper_mc.yaml";
  Study study = LoadOrDie(path);
  const std::string before = study.resolved_yaml;
  const Status status = ApplyOverrides({0, std::nullopt}, &study);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_NE(status.message.find("--samples = 0"), std::string::npos) << status.message;
  EXPECT_EQ(study.resolved_yaml, before);
}

}  // namespace
}  // namespace perch
