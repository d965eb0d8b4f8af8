// The Monte Carlo path end to end: determinism across threads and block sizes, prefix stability,
// failing samples recorded without stopping the batch, and replay of one sample.
#include "reports/mc_run.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/format.h"
#include "engine/run.h"
#include "engine/study.h"

namespace perch {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

Study LoadOrDie(const std::string& yaml) {
  Study study;
  std::string error;
  EXPECT_TRUE(LoadStudyFromText(yaml, "test.yaml", &study, &error)) << error;
  return study;
}

const char* kStudy = R"(
name: mc_test
monte_carlo:
  samples: 300
  seed: 7
  sampler: SAMPLER
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    w0_mps: !Gaussian {mean: 0, stddev: 0.1}
    z0_m: !TruncatedGaussian {mean: 0, stddev: 0.02, min: -0.03, max: 0.03}
)";

std::string StudyWith(const std::string& sampler) {
  std::string text = kStudy;
  text.replace(text.find("SAMPLER"), 7, sampler);
  return text;
}

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("perch_mc_test_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

McResult RunInto(const Study& study, const std::string& dir, int threads, std::uint64_t block) {
  McOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.block_size = block;
  options.quiet = true;
  options.engine_version = "test";
  return RunMonteCarlo(study, options);
}

class DeterminismTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterminismTest, RecordsAndSummaryIdenticalForThreadsAndBlockSizes) {
  const Study study = LoadOrDie(StudyWith(GetParam()));
  const std::string a = TempDir("det_a_" + GetParam()), b = TempDir("det_b_" + GetParam());
  ASSERT_EQ(RunInto(study, a, 1, 1024).exit_code, 0);
  ASSERT_EQ(RunInto(study, b, 2, 7).exit_code, 0);
  const std::string records = ReadFile(a + "/records.csv");
  EXPECT_EQ(Lines(records).size(), 2u + 300u * 2u);  // comment, header, one row per sample and controller
  EXPECT_EQ(records, ReadFile(b + "/records.csv"));
  EXPECT_EQ(ReadFile(a + "/summary.json"), ReadFile(b + "/summary.json"));
}

INSTANTIATE_TEST_SUITE_P(Samplers, DeterminismTest, ::testing::Values("pseudo_random", "sobol", "latin_hypercube"));

TEST(McRunTest, PrefixStableForPseudoRandomAndSobol) {
  for (const std::string sampler : {"pseudo_random", "sobol"}) {
    Study small = LoadOrDie(StudyWith(sampler));
    std::string text = StudyWith(sampler);
    text.replace(text.find("samples: 300"), 12, "samples: 600");
    Study large = LoadOrDie(text);
    const std::string a = TempDir("prefix_a"), b = TempDir("prefix_b");
    ASSERT_EQ(RunInto(small, a, 2, 64).exit_code, 0);
    ASSERT_EQ(RunInto(large, b, 2, 64).exit_code, 0);
    const std::vector<std::string> la = Lines(ReadFile(a + "/records.csv"));
    const std::vector<std::string> lb = Lines(ReadFile(b + "/records.csv"));
    ASSERT_EQ(la.size(), 2u + 600u);
    ASSERT_EQ(lb.size(), 2u + 1200u);
    for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << sampler << " line " << i;
  }
}

TEST(McRunTest, FailingSamplesAreRecordedWithTheirReasonAndTheBatchGoesOn) {
  // Mass dispersions below -0.235 kg leave no physical plant: those samples must fail with a
  // reason, the others must run, and every sample must appear in the records.
  const Study study = LoadOrDie(R"(
name: failing
monte_carlo:
  samples: 200
  seed: 3
  perturbations:
    mass_kg: !Uniform {min: -0.4, max: 0.0}
)");
  const std::string dir = TempDir("failing");
  const McResult result = RunInto(study, dir, 2, 16);
  ASSERT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.samples_done, 200u);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  ASSERT_EQ(lines.size(), 2u + 400u);
  int failed = 0, ran = 0;
  for (std::size_t i = 2; i < lines.size(); ++i) {
    if (lines[i].find("solver_failure") != std::string::npos) {
      EXPECT_NE(lines[i].find("dispersed plant is invalid"), std::string::npos) << lines[i];
      ++failed;
    } else {
      ++ran;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(ran, 0);
  EXPECT_NE(ReadFile(dir + "/summary.json").find("\"solver_failure\""), std::string::npos);
}

TEST(McRunTest, ReplayOfOneSampleReproducesItsRecordBitForBit) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string dir = TempDir("replay");
  ASSERT_EQ(RunInto(study, dir, 2, 32).exit_code, 0);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  ASSERT_TRUE(MakeSampleSource(study, 300, &draw, &columns, &error)) << error;
  Simulator simulator(study.simulation.solver);
  for (std::uint64_t sample : {0u, 17u, 299u}) {
    for (std::size_t k = 0; k < study.controllers.size(); ++k) {
      std::vector<TraceRow> trace;  // replay writes a time series: the outcome must not change
      const RunResult r = RunOne(study, k, draw(sample), &simulator, &trace);
      const std::string& row = lines[2 + sample * study.controllers.size() + k];
      const std::string expected_prefix = std::to_string(sample) + "," + study.controllers[k].name + ",";
      EXPECT_EQ(row.rfind(expected_prefix, 0), 0u) << row;
      EXPECT_NE(row.find("," + FormatDouble(r.outcome.state[kU]) + ","), std::string::npos) << row;
      EXPECT_NE(row.find("," + FormatDouble(r.outcome.time_s) + ","), std::string::npos) << row;
      EXPECT_FALSE(trace.empty());
    }
  }
}

TEST(McRunTest, CasesOnlyStudyRunsItsCasesAsSamples) {
  Study study;
  std::string error;
  ASSERT_TRUE(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study, &error))
      << error;
  const std::string dir = TempDir("cases");
  const McResult result = RunInto(study, dir, 2, 1024);
  ASSERT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.samples_done, 7u);
}

TEST(McRunTest, UntilHalfwidthStopsWhenEveryIntervalIsNarrowEnough) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  McOptions options;
  options.out_dir = TempDir("halfwidth");
  options.quiet = true;
  options.block_size = 256;
  options.until_halfwidth = 0.04;
  options.max_samples = 100000;
  const McResult result = RunMonteCarlo(study, options);
  ASSERT_EQ(result.exit_code, 0);
  // A Wilson half-width of 0.04 needs at most ~600 samples (p = 0.5); it must stop well before the cap,
  // on a block boundary.
  EXPECT_LE(result.samples_done, 1024u);
  EXPECT_EQ(result.samples_done % 256, 0u);
  EXPECT_NE(ReadFile(options.out_dir + "/summary.json").find("\"reached\": true"), std::string::npos);
}

}  // namespace
}  // namespace perch
