// The Monte Carlo path end to end: determinism across threads and block sizes, prefix stability,
// failing samples recorded without stopping the batch, and replay of one sample.
#include "cli/mc_command.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/format.h"
#include "engine/run.h"
#include "engine/study_reader.h"
#include "cli/cli_support.h"
#include "cli/exit_codes.h"
#include "reports/mc_merge.h"
#include "reports/records_csv.h"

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

McFolderResult RunInto(const Study& study, const std::string& dir, int threads, std::uint64_t block) {
  McFolderOptions options;
  options.folder.dir = dir;
  options.run.threads = threads;
  options.run.block_size = block;
  options.quiet = true;
  options.engine_version = "test";
  return RunMonteCarloIntoFolder(study, options);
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
  const McFolderResult result = RunInto(study, dir, 2, 16);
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
      const RunResult r = RunOne(study, k, draw(sample), sample, &simulator, &trace);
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
  const McFolderResult result = RunInto(study, dir, 2, 1024);
  ASSERT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.samples_done, 7u);
}

TEST(McRunTest, UntilHalfwidthStopsWhenEveryIntervalIsNarrowEnough) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  McFolderOptions options;
  options.folder.dir = TempDir("halfwidth");
  options.quiet = true;
  options.run.block_size = 256;
  options.run.until_halfwidth = 0.04;
  options.run.max_samples = 100000;
  const McFolderResult result = RunMonteCarloIntoFolder(study, options);
  ASSERT_EQ(result.exit_code, 0);
  // A Wilson half-width of 0.04 needs at most ~600 samples (p = 0.5); it must stop well before the cap,
  // on a block boundary.
  EXPECT_LE(result.samples_done, 1024u);
  EXPECT_EQ(result.samples_done % 256, 0u);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(options.folder.dir + "/summary.json"));
  EXPECT_EQ(summary["target_reached"], true);
  EXPECT_EQ(summary["complete"], true);
}

// At the cap without the target: the files are whole (complete), but summary.json and the exit
// status say the target was not reached.
TEST(McRunTest, UntilHalfwidthStoppedByTheCapSaysTheTargetWasNotReached) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  McFolderOptions options;
  options.folder.dir = TempDir("halfwidth_cap");
  options.quiet = true;
  options.run.block_size = 256;
  options.run.until_halfwidth = 0.01;  // needs ~9600 samples at p = 0.5
  options.run.max_samples = 512;
  const McFolderResult result = RunMonteCarloIntoFolder(study, options);
  EXPECT_EQ(result.exit_code, kExitTargetNotReached);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(result.samples_done, 512u);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(options.folder.dir + "/summary.json"));
  EXPECT_EQ(summary["target_reached"], false);
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["until_halfwidth"]["max_samples"], 512);
  EXPECT_NE(result.summary_text.find("NOT reached"), std::string::npos);
}

// --- Shards, merge, checkpoint and resume (issue 7) ---

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

TEST(McShardTest, ShardsMergeIntoFilesIdenticalToTheSingleRun) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string single = TempDir("shard_single");
  ASSERT_EQ(RunInto(study, single, 2, 64).exit_code, 0);
  MergeOptions merge;
  for (int k = 3; k >= 1; --k) {  // any order
    McFolderOptions options;
    options.folder.dir = TempDir("shard_" + std::to_string(k));
    options.quiet = true;
    options.run.block_size = 50;  // chunking differs from the single run's: must not matter
    options.engine_version = "test";
    options.run.shard_index = k;
    options.run.shard_count = 3;
    ASSERT_EQ(RunMonteCarloIntoFolder(study, options).exit_code, 0);
    EXPECT_FALSE(std::filesystem::exists(options.folder.dir + "/summary.json"));
    merge.shard_dirs.push_back(options.folder.dir);
  }
  merge.out_dir = TempDir("shard_merged");
  ASSERT_EQ(ExitCodeOf(MergeShards(merge).status), 0);
  EXPECT_EQ(ReadFile(single + "/records.csv"), ReadFile(merge.out_dir + "/records.csv"));
  EXPECT_EQ(ReadFile(single + "/summary.json"), ReadFile(merge.out_dir + "/summary.json"));
  EXPECT_EQ(ReadFile(single + "/study.resolved.yaml"), ReadFile(merge.out_dir + "/study.resolved.yaml"));

  // A missing shard and a damaged one are refused by name.
  MergeOptions two = merge;
  two.shard_dirs.pop_back();
  two.out_dir = TempDir("shard_two");
  const Status missing = MergeShards(two).status;
  EXPECT_EQ(ExitCodeOf(missing), kExitBadInput);
  EXPECT_NE(missing.message.find("missing"), std::string::npos) << missing.message;
  std::string rows = ReadFile(merge.shard_dirs[0] + "/records.csv");
  rows[rows.size() - 5] = rows[rows.size() - 5] == '1' ? '2' : '1';
  WriteFile(merge.shard_dirs[0] + "/records.csv", rows);
  MergeOptions damaged = merge;
  damaged.out_dir = TempDir("shard_damaged");
  const Status refused = MergeShards(damaged).status;
  EXPECT_EQ(ExitCodeOf(refused), kExitBadInput);
  EXPECT_NE(refused.message.find("damaged"), std::string::npos) << refused.message;
}

McFolderResult ResumeInto(const Study& study, const std::string& dir, std::uint64_t block) {
  McFolderOptions options;
  options.folder.dir = dir;
  options.run.threads = 2;
  options.run.block_size = block;
  options.quiet = true;
  options.engine_version = "test";
  options.folder.resume = true;
  return RunMonteCarloIntoFolder(study, options);
}

std::vector<std::string> ChunkLines(const std::string& dir) { return Lines(ReadFile(dir + "/records.chunks")); }

TEST(McResumeTest, ATornLastChunkIsRedoneAndTheFilesEndIdentical) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  const std::string reference = TempDir("resume_ref"), dir = TempDir("resume_torn");
  ASSERT_EQ(RunInto(study, reference, 2, 40).exit_code, 0);
  ASSERT_EQ(RunInto(study, dir, 2, 40).exit_code, 0);
  // What a kill -9 leaves: three chunks named, the fourth written halfway, no summary.
  const std::vector<std::string> chunks = ChunkLines(dir);
  ASSERT_EQ(chunks.size(), 2u + 8u);  // comment, run line, 300 / 40 -> 8 chunks
  std::string manifest;
  for (std::size_t i = 0; i < 5; ++i) manifest += chunks[i] + "\n";
  manifest += chunks[5].substr(0, 9);  // a torn manifest line too
  WriteFile(dir + "/records.chunks", manifest);
  std::istringstream third(chunks[4]);  // "chunk FIRST SAMPLES END HASH"
  std::string word;
  std::uint64_t first = 0, samples = 0, end_of_third = 0;
  third >> word >> first >> samples >> end_of_third;
  ASSERT_EQ(first + samples, 120u);
  ASSERT_EQ(::truncate((dir + "/records.csv").c_str(), static_cast<off_t>(end_of_third + 300)), 0);
  std::filesystem::remove(dir + "/summary.json");
  const McFolderResult resumed = ResumeInto(study, dir, 40);
  ASSERT_EQ(resumed.exit_code, 0);
  EXPECT_EQ(resumed.resumed_from, 120u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
  EXPECT_EQ(ReadFile(reference + "/records.chunks"), ReadFile(dir + "/records.chunks"));
  // A resume of a finished run runs nothing and changes nothing.
  const McFolderResult again = ResumeInto(study, dir, 40);
  ASSERT_EQ(again.exit_code, 0);
  EXPECT_EQ(again.resumed_from, 300u);
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

TEST(McResumeTest, ACorruptChunkAndEverythingAfterItIsRedone) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string reference = TempDir("corrupt_ref"), dir = TempDir("corrupt");
  ASSERT_EQ(RunInto(study, reference, 2, 64).exit_code, 0);
  ASSERT_EQ(RunInto(study, dir, 2, 64).exit_code, 0);
  std::string rows = ReadFile(dir + "/records.csv");
  rows[rows.size() / 2] ^= 1;  // one flipped bit inside a middle chunk
  WriteFile(dir + "/records.csv", rows);
  const McFolderResult resumed = ResumeInto(study, dir, 64);
  ASSERT_EQ(resumed.exit_code, 0);
  EXPECT_GT(resumed.resumed_from, 0u);
  EXPECT_LT(resumed.resumed_from, 300u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

TEST(McResumeTest, AResumeWithAChangedStudyIsRefusedNamingTheDifference) {
  const std::string dir = TempDir("changed");
  ASSERT_EQ(RunInto(LoadOrDie(StudyWith("sobol")), dir, 2, 64).exit_code, 0);
  std::string text = StudyWith("sobol");
  text.replace(text.find("seed: 7"), 7, "seed: 8");
  testing::internal::CaptureStderr();
  EXPECT_EQ(ResumeInto(LoadOrDie(text), dir, 64).exit_code, kExitBadInput);
  const std::string message = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("monte_carlo.seed: 7 (before) vs 8 (now)"), std::string::npos) << message;
  // A different block size (chunking) is a different run, too.
  testing::internal::CaptureStderr();
  EXPECT_EQ(ResumeInto(LoadOrDie(StudyWith("sobol")), dir, 32).exit_code, kExitBadInput);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("block = 64"), std::string::npos);
}

TEST(McResumeTest, ANonEmptyFolderNeedsResumeOrForce) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string dir = TempDir("nonempty");
  std::filesystem::create_directories(dir);
  WriteFile(dir + "/notes.txt", "mine\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunInto(study, dir, 2, 64).exit_code, kExitBadInput);
  const std::string message = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("is not empty: pass --resume"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir + "/records.csv"));
  McFolderOptions options;
  options.folder.dir = dir;
  options.quiet = true;
  options.folder.force = true;
  ASSERT_EQ(RunMonteCarloIntoFolder(study, options).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));  // --force replaces perch's files only
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
}

TEST(McRecordsTest, RowsParseBackToTheValuesTheSummaryUses) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  ASSERT_TRUE(MakeSampleSource(study, 300, &draw, &columns, &error));
  const RecordsLayout layout = MakeRecordsLayout(study, columns);
  Simulator simulator(study.simulation.solver);
  std::vector<Perturbation> perturbations;
  std::vector<RunResult> results;
  for (std::uint64_t i = 0; i < 20; ++i) {
    perturbations.push_back(draw(40 + i));
    for (std::size_t k = 0; k < study.controllers.size(); ++k) results.push_back(RunOne(study, k, perturbations.back(), 40 + i, &simulator));
  }
  std::string rows;
  FormatRecordRows(layout, 40, perturbations, results, &rows);
  std::vector<RunResult> parsed;
  std::uint64_t samples = 0;
  ASSERT_TRUE(ParseRecordRows(layout, rows, 40, &parsed, &samples, &error)) << error;
  ASSERT_EQ(samples, 20u);
  ASSERT_EQ(parsed.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(parsed[i].outcome.kind, results[i].outcome.kind);
    EXPECT_EQ(parsed[i].verdict.success, results[i].verdict.success);
    EXPECT_EQ(parsed[i].verdict.contact, results[i].verdict.contact);
    EXPECT_EQ(parsed[i].outcome.time_s, results[i].outcome.time_s);
    EXPECT_EQ(parsed[i].outcome.steps, results[i].outcome.steps);
    for (std::size_t q : {kX, kZ, kPitch, kU, kW, kQ}) EXPECT_EQ(parsed[i].outcome.state[q], results[i].outcome.state[q]);
    if (results[i].verdict.contact) {
      for (std::size_t c = 0; c < kCriterionCount; ++c) EXPECT_EQ(parsed[i].verdict.margins[c], results[i].verdict.margins[c]);
    }
  }
  // The perturbations come back too, one per sample, and the header gives back the columns.
  std::vector<Perturbation> parsed_perturbations;
  parsed.clear();
  ASSERT_TRUE(ParseRecordRows(layout, rows, 40, &parsed, &samples, &error, &parsed_perturbations)) << error;
  EXPECT_EQ(parsed_perturbations, perturbations);
  std::vector<PerturbationTarget> header_columns;
  ASSERT_TRUE(ParseRecordsHeader(RecordsCsvHeader(columns), &header_columns, &error)) << error;
  EXPECT_EQ(header_columns, columns);
  EXPECT_FALSE(ParseRecordsHeader("sample,controller,d_nonsense,outcome", &header_columns, &error));
  EXPECT_FALSE(ParseRecordsHeader(RecordsCsvHeader(columns) + ",extra", &header_columns, &error));
  std::uint64_t first_sample = 0;
  ASSERT_TRUE(ParseRecordSample(rows, &first_sample));
  EXPECT_EQ(first_sample, 40u);
  // Rows of the wrong sample, or a torn last row, are refused.
  EXPECT_FALSE(ParseRecordRows(layout, rows, 41, &parsed, &samples, &error));
  EXPECT_FALSE(ParseRecordRows(layout, rows.substr(0, rows.size() - 3), 40, &parsed, &samples, &error));
}

TEST(McWallClockTest, ARunStoppedByTheWallClockIsItsOwnOutcomeMarkedNotReproducible) {
  // 1 ns: every run is stopped after its first step, long before any contact.
  const Study study = LoadOrDie(R"(
name: wall
simulation:
  max_wall_seconds: 1e-9
monte_carlo:
  samples: 4
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
)");
  const std::string dir = TempDir("wall");
  ASSERT_EQ(RunInto(study, dir, 1, 4).exit_code, 0);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  ASSERT_EQ(lines.size(), 2u + 8u);
  for (std::size_t i = 2; i < lines.size(); ++i) {
    EXPECT_NE(lines[i].find(",wall_clock_limit,0,"), std::string::npos) << lines[i];
    EXPECT_NE(lines[i].find("not reproducible"), std::string::npos) << lines[i];
  }
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"reproducible\": false"), std::string::npos);
  EXPECT_NE(summary.find("\"not_reproducible\""), std::string::npos);
  // Without the limit (the default) the summary says nothing about it.
  const std::string plain = TempDir("wall_off");
  ASSERT_EQ(RunInto(LoadOrDie(StudyWith("sobol")), plain, 2, 64).exit_code, 0);
  EXPECT_EQ(ReadFile(plain + "/summary.json").find("reproducible"), std::string::npos);
}

}  // namespace
}  // namespace perch
