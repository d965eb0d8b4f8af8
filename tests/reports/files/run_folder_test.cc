// The Monte Carlo run into a folder (RunMonteCarloIntoFolder) end to end: determinism across
// threads and block sizes, prefix stability, failing samples recorded without stopping the batch,
// replay of one sample, shards, resume and the Status of each way a run ends.
#include "reports/files/run_folder.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <nlohmann/json.hpp>

#include "engine/core/format.h"
#include "engine/core/hash.h"
#include "engine/core/statistics.h"
#include "engine/run.h"
#include "engine/study/study_reader.h"
#include "reports/files/mc_merge.h"
#include "reports/files/records_csv.h"
#include "reports/files/zstd_frames.h"
#include "tests/status_testing.h"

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
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "test.yaml", &study)));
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

// The entry point's Status beside its summary.
struct McOutcome : McFolderSummary {
  Status status;
};

McOutcome RunStudy(const Study& study, const McFolderOptions& options) {
  McOutcome outcome;
  outcome.status = RunMonteCarloIntoFolder(study, options, &outcome);
  return outcome;
}

McOutcome RunInto(const Study& study, const std::string& dir, int threads, std::uint64_t block,
                  RecordsFormat records = RecordsFormat::kCsv) {
  McFolderOptions options;
  options.folder.dir = dir;
  options.folder.records = records;
  options.run.control.threads = threads;
  options.run.control.block_size = block;
  options.engine_version = "test";
  return RunStudy(study, options);
}

class DeterminismTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterminismTest, RecordsAndSummaryIdenticalForThreadsAndBlockSizes) {
  const Study study = LoadOrDie(StudyWith(GetParam()));
  const std::string a = TempDir("det_a_" + GetParam()), b = TempDir("det_b_" + GetParam());
  ASSERT_EQ(RunInto(study, a, 1, 1024).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, b, 2, 7).status.code, StatusCode::kOk);
  const std::string records = ReadFile(a + "/records.csv");
  EXPECT_EQ(Lines(records).size(), 1u + 300u * 2u);  // header, one row per sample and controller
  EXPECT_EQ(records, ReadFile(b + "/records.csv"));
  EXPECT_EQ(ReadFile(a + "/summary.json"), ReadFile(b + "/summary.json"));
}

INSTANTIATE_TEST_SUITE_P(Samplers, DeterminismTest, ::testing::Values("pseudo_random", "sobol", "latin_hypercube"));

// --records csv.zst: the same bytes for any thread count and block size, decompressing to the
// records.csv of --records csv; the summary is the same for every format.
TEST(McRecordsFormatTest, CompressedRecordsAreDeterministicAndTheSummaryIndependentOfTheFormat) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string plain = TempDir("format_csv"), a = TempDir("format_zst_a"), b = TempDir("format_zst_b");
  ASSERT_EQ(RunInto(study, plain, 2, 64).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, a, 1, 1024, RecordsFormat::kCsvZst).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, b, 2, 1024, RecordsFormat::kCsvZst).status.code, StatusCode::kOk);
  const std::string compressed = ReadFile(a + "/records.csv.zst");
  EXPECT_EQ(compressed, ReadFile(b + "/records.csv.zst"));
  std::string text;
  const Status decompressed = DecompressFrames(compressed, &text);
  ASSERT_TRUE(decompressed.ok()) << decompressed.message;
  EXPECT_EQ(text, ReadFile(plain + "/records.csv"));
  EXPECT_FALSE(std::filesystem::exists(a + "/records.csv"));
  EXPECT_EQ(ReadFile(plain + "/records.schema.json"), ReadFile(a + "/records.schema.json"));
  for (RecordsFormat format : {RecordsFormat::kCsvZst, RecordsFormat::kFailures, RecordsFormat::kNone}) {
    const std::string dir = TempDir("format_" + ToString(format) + "_summary");
    ASSERT_EQ(RunInto(study, dir, 2, 64, format).status.code, StatusCode::kOk);
    EXPECT_EQ(ReadFile(plain + "/summary.json"), ReadFile(dir + "/summary.json")) << ToString(format);
  }
}

TEST(McRunTest, PrefixStableForPseudoRandomAndSobol) {
  for (const std::string sampler : {"pseudo_random", "sobol"}) {
    Study small = LoadOrDie(StudyWith(sampler));
    std::string text = StudyWith(sampler);
    text.replace(text.find("samples: 300"), 12, "samples: 600");
    Study large = LoadOrDie(text);
    const std::string a = TempDir("prefix_a"), b = TempDir("prefix_b");
    ASSERT_EQ(RunInto(small, a, 2, 64).status.code, StatusCode::kOk);
    ASSERT_EQ(RunInto(large, b, 2, 64).status.code, StatusCode::kOk);
    const std::vector<std::string> la = Lines(ReadFile(a + "/records.csv"));
    const std::vector<std::string> lb = Lines(ReadFile(b + "/records.csv"));
    ASSERT_EQ(la.size(), 1u + 600u);  // the header, then the rows
    ASSERT_EQ(lb.size(), 1u + 1200u);
    for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << sampler << " line " << i;
  }
}

TEST(McRunTest, FailingSamplesAreRecordedWithTheirReasonAndTheBatchGoesOn) {
  // Mass dispersions below -0.235 kg leave no physical plant: those samples must be recorded with a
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
  const McOutcome result = RunInto(study, dir, 2, 16);
  ASSERT_EQ(result.status.code, StatusCode::kOk);
  EXPECT_EQ(result.samples_done, 200u);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  ASSERT_EQ(lines.size(), 1u + 400u);
  int failed = 0, ran = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].find(",invalid_sample,") != std::string::npos) {
      EXPECT_NE(lines[i].find("dispersed plant is not physical: plant.mass_kg = "), std::string::npos) << lines[i];
      ++failed;
    } else {
      ++ran;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(ran, 0);
  EXPECT_EQ(ReadFile(dir + "/summary.json").find("\"solver_failure\""), std::string::npos);
}

TEST(McRunTest, ReplayOfOneSampleReproducesItsRecordBitForBit) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string dir = TempDir("replay");
  ASSERT_EQ(RunInto(study, dir, 2, 32).status.code, StatusCode::kOk);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  ASSERT_TRUE(IsOk(MakeSampleSource(study, 300, &draw, &columns)));
  Simulator simulator(study.simulation.solver);
  for (std::uint64_t sample : {0u, 17u, 299u}) {
    for (std::size_t k = 0; k < study.controllers.size(); ++k) {
      std::vector<TraceRow> trace;  // replay writes a time series: the outcome must not change
      const RunResult r = RunOne(study, k, draw(sample), sample, &simulator, &trace);
      const std::string& row = lines[1 + sample * study.controllers.size() + k];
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
  ASSERT_TRUE(IsOk(LoadStudyFromFile(std::string(PERCH_SOURCE_DIR) + "/configs/paper_cases.yaml", &study)));
  const std::string dir = TempDir("cases");
  const McOutcome result = RunInto(study, dir, 2, 1024);
  ASSERT_EQ(result.status.code, StatusCode::kOk);
  EXPECT_EQ(result.samples_done, 7u);
}

TEST(McRunTest, UntilHalfwidthStopsWhenEveryIntervalIsNarrowEnough) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  McFolderOptions options;
  options.folder.dir = TempDir("halfwidth");
  options.run.control.block_size = 256;
  options.run.until_halfwidth = 0.04;
  options.run.max_samples = 100000;
  const McOutcome result = RunStudy(study, options);
  ASSERT_EQ(result.status.code, StatusCode::kOk);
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
  options.run.control.block_size = 256;
  options.run.until_halfwidth = 0.01;  // needs ~9600 samples at p = 0.5
  options.run.max_samples = 512;
  const McOutcome result = RunStudy(study, options);
  EXPECT_EQ(result.status.code, StatusCode::kTargetNotReached);
  EXPECT_EQ(result.samples_done, 512u);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(options.folder.dir + "/summary.json"));
  EXPECT_EQ(summary["target_reached"], false);
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["until_halfwidth"]["max_samples"], 512);
  EXPECT_NE(result.status.message.find("not reached"), std::string::npos) << result.status.message;
}

// --- Shards, merge, checkpoint and resume (issue 7) ---

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

TEST(McShardTest, ShardsMergeIntoFilesIdenticalToTheSingleRun) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string single = TempDir("shard_single");
  ASSERT_EQ(RunInto(study, single, 2, 64).status.code, StatusCode::kOk);
  MergeOptions merge;
  for (int k = 3; k >= 1; --k) {  // any order
    McFolderOptions options;
    options.folder.dir = TempDir("shard_" + std::to_string(k));
      options.run.control.block_size = 50;  // chunking differs from the single run's: must not matter
    options.engine_version = "test";
    options.run.shard_index = k;
    options.run.shard_count = 3;
    ASSERT_EQ(RunStudy(study, options).status.code, StatusCode::kOk);
    EXPECT_FALSE(std::filesystem::exists(options.folder.dir + "/summary.json"));
    merge.shard_dirs.push_back(options.folder.dir);
  }
  merge.out_dir = TempDir("shard_merged");
  ASSERT_EQ(MergeShards(merge).status.code, StatusCode::kOk);
  EXPECT_EQ(ReadFile(single + "/records.csv"), ReadFile(merge.out_dir + "/records.csv"));
  EXPECT_EQ(ReadFile(single + "/summary.json"), ReadFile(merge.out_dir + "/summary.json"));
  EXPECT_EQ(ReadFile(single + "/study.resolved.yaml"), ReadFile(merge.out_dir + "/study.resolved.yaml"));

  // A missing shard and a damaged one are refused by name.
  MergeOptions two = merge;
  two.shard_dirs.pop_back();
  two.out_dir = TempDir("shard_two");
  const Status missing = MergeShards(two).status;
  EXPECT_EQ(missing.code, StatusCode::kBadInput);
  EXPECT_NE(missing.message.find("missing"), std::string::npos) << missing.message;
  std::string rows = ReadFile(merge.shard_dirs[0] + "/records.csv");
  rows[rows.size() - 5] = rows[rows.size() - 5] == '1' ? '2' : '1';
  WriteFile(merge.shard_dirs[0] + "/records.csv", rows);
  MergeOptions damaged = merge;
  damaged.out_dir = TempDir("shard_damaged");
  const Status refused = MergeShards(damaged).status;
  EXPECT_EQ(refused.code, StatusCode::kBadInput);
  EXPECT_NE(refused.message.find("damaged"), std::string::npos) << refused.message;
}

McOutcome ResumeInto(const Study& study, const std::string& dir, std::uint64_t block) {
  McFolderOptions options;
  options.folder.dir = dir;
  options.run.control.threads = 2;
  options.run.control.block_size = block;
  options.engine_version = "test";
  options.folder.resume = true;
  return RunStudy(study, options);
}

std::vector<std::string> ChunkLines(const std::string& dir) { return Lines(ReadFile(dir + "/records.chunks")); }

// A manifest line "chunk FIRST SAMPLES END HASH": its samples and the byte offset where it ends.
struct ChunkLine {
  std::uint64_t first = 0, samples = 0, end = 0;
};
ChunkLine ParseChunkLine(const std::string& line) {
  std::istringstream in(line);
  std::string word;
  ChunkLine c;
  in >> word >> c.first >> c.samples >> c.end;
  return c;
}

// What a kill -9 leaves of a run in blocks of 40: records.chunks names the first three chunks (and
// `torn_line` bytes of the fourth's line), records.csv keeps `torn_bytes` of the fourth chunk, and
// there is no summary. Returns the byte offset where the third chunk ends.
std::uint64_t KeepThreeChunks(const std::string& dir, std::size_t torn_line, off_t torn_bytes) {
  const std::vector<std::string> chunks = ChunkLines(dir);
  std::string manifest;
  for (std::size_t i = 0; i < 5; ++i) manifest += chunks[i] + "\n";  // comment, run line, 3 chunks
  manifest += chunks[5].substr(0, torn_line);
  WriteFile(dir + "/records.chunks", manifest);
  const ChunkLine third = ParseChunkLine(chunks[4]);
  EXPECT_EQ(third.first + third.samples, 120u);
  EXPECT_EQ(::truncate((dir + "/records.csv").c_str(), static_cast<off_t>(third.end) + torn_bytes), 0);
  std::filesystem::remove(dir + "/summary.json");
  return third.end;
}

TEST(McResumeTest, ATornLastChunkIsRedoneAndTheFilesEndIdentical) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  const std::string reference = TempDir("resume_ref"), dir = TempDir("resume_torn");
  ASSERT_EQ(RunInto(study, reference, 2, 40).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, dir, 2, 40).status.code, StatusCode::kOk);
  ASSERT_EQ(ChunkLines(dir).size(), 2u + 8u);  // comment, run line, 300 / 40 -> 8 chunks
  // Three chunks named, the fourth written halfway, a torn manifest line too.
  KeepThreeChunks(dir, 9, 300);
  const McOutcome resumed = ResumeInto(study, dir, 40);
  ASSERT_EQ(resumed.status.code, StatusCode::kOk);
  EXPECT_EQ(resumed.resumed_from, 120u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
  EXPECT_EQ(ReadFile(reference + "/records.chunks"), ReadFile(dir + "/records.chunks"));
  // A resume of a finished run runs nothing and changes nothing.
  const McOutcome again = ResumeInto(study, dir, 40);
  ASSERT_EQ(again.status.code, StatusCode::kOk);
  EXPECT_EQ(again.resumed_from, 300u);
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

TEST(McResumeTest, ACorruptChunkAndEverythingAfterItIsRedone) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string reference = TempDir("corrupt_ref"), dir = TempDir("corrupt");
  ASSERT_EQ(RunInto(study, reference, 2, 64).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, dir, 2, 64).status.code, StatusCode::kOk);
  std::string rows = ReadFile(dir + "/records.csv");
  rows[rows.size() / 2] ^= 1;  // one flipped bit inside a middle chunk
  WriteFile(dir + "/records.csv", rows);
  const McOutcome resumed = ResumeInto(study, dir, 64);
  ASSERT_EQ(resumed.status.code, StatusCode::kOk);
  EXPECT_GT(resumed.resumed_from, 0u);
  EXPECT_LT(resumed.resumed_from, 300u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

TEST(McResumeTest, AResumeWithAChangedStudyIsRefusedNamingTheDifference) {
  const std::string dir = TempDir("changed");
  ASSERT_EQ(RunInto(LoadOrDie(StudyWith("sobol")), dir, 2, 64).status.code, StatusCode::kOk);
  std::string text = StudyWith("sobol");
  text.replace(text.find("seed: 7"), 7, "seed: 8");
  const McOutcome changed = ResumeInto(LoadOrDie(text), dir, 64);
  EXPECT_EQ(changed.status.code, StatusCode::kBadInput);
  const std::string message = changed.status.message;
  EXPECT_NE(message.find("monte_carlo.seed: 7 (before) vs 8 (now)"), std::string::npos) << message;
  // A different block size (chunking) is a different run, too.
  const McOutcome reblocked = ResumeInto(LoadOrDie(StudyWith("sobol")), dir, 32);
  EXPECT_EQ(reblocked.status.code, StatusCode::kBadInput);
  EXPECT_NE(reblocked.status.message.find("block = 64"), std::string::npos) << reblocked.status.message;
}

TEST(McResumeTest, ANonEmptyFolderNeedsResumeOrForce) {
  const Study study = LoadOrDie(StudyWith("sobol"));
  const std::string dir = TempDir("nonempty");
  std::filesystem::create_directories(dir);
  WriteFile(dir + "/notes.txt", "mine\n");
  const McOutcome refused = RunInto(study, dir, 2, 64);
  EXPECT_EQ(refused.status.code, StatusCode::kBadInput);
  const std::string message = refused.status.message;
  EXPECT_NE(message.find("is not empty: pass --resume"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir + "/records.csv"));
  McFolderOptions options;
  options.folder.dir = dir;
  options.folder.force = true;
  ASSERT_EQ(RunStudy(study, options).status.code, StatusCode::kOk);
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));  // --force replaces perch's files only
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
}

TEST(McRecordsTest, RowsParseBackToTheValuesTheSummaryUses) {
  const Study study = LoadOrDie(StudyWith("pseudo_random"));
  std::function<Perturbation(std::uint64_t)> draw;
  std::vector<PerturbationTarget> columns;
  std::string error;
  ASSERT_TRUE(IsOk(MakeSampleSource(study, 300, &draw, &columns)));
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
  ASSERT_TRUE(IsOk(ParseRecordRows(layout, rows, 40, &parsed, &samples)));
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
  ASSERT_TRUE(IsOk(ParseRecordRows(layout, rows, 40, &parsed, &samples, &parsed_perturbations)));
  EXPECT_EQ(parsed_perturbations, perturbations);
  std::vector<PerturbationTarget> header_columns;
  const Status header = ParseRecordsHeader(RecordsCsvHeader(layout), &header_columns);
  ASSERT_TRUE(header.ok()) << header.message;
  EXPECT_EQ(header_columns, columns);
  EXPECT_EQ(ParseRecordsHeader("sample,controller,d_nonsense,outcome", &header_columns).code, StatusCode::kBadInput);
  EXPECT_EQ(ParseRecordsHeader(RecordsCsvHeader(layout) + ",extra", &header_columns).code, StatusCode::kBadInput);
  std::uint64_t first_sample = 0;
  ASSERT_TRUE(ParseRecordSample(rows, &first_sample));
  EXPECT_EQ(first_sample, 40u);
  // Rows of the wrong sample, or a torn last row, are refused.
  EXPECT_TRUE(IsBadInput(ParseRecordRows(layout, rows, 41, &parsed, &samples)));
  EXPECT_TRUE(IsBadInput(ParseRecordRows(layout, rows.substr(0, rows.size() - 3), 40, &parsed, &samples)));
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
  ASSERT_EQ(RunInto(study, dir, 1, 4).status.code, StatusCode::kOk);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  ASSERT_EQ(lines.size(), 1u + 8u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_NE(lines[i].find(",wall_clock_limit,0,"), std::string::npos) << lines[i];
    EXPECT_NE(lines[i].find("not reproducible"), std::string::npos) << lines[i];
  }
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"reproducible\": false"), std::string::npos);
  EXPECT_NE(summary.find("\"not_reproducible\""), std::string::npos);
  // Without the limit (the default) the summary says nothing about it.
  const std::string plain = TempDir("wall_off");
  ASSERT_EQ(RunInto(LoadOrDie(StudyWith("sobol")), plain, 2, 64).status.code, StatusCode::kOk);
  EXPECT_EQ(ReadFile(plain + "/summary.json").find("reproducible"), std::string::npos);
}

// --- Invalid dispersed plants (issue 13, section 2, item 2) ---

// mass_kg ~ Normal(0, 0.2) around 0.235 kg: P(mass <= 0) = Phi(-1.175) = 0.12 of the samples have no
// physical plant; P(d >= 0.188) = 0.17 more are too heavy to hover (max_thrust_ratio 1.8).
const char* kHeavyStudy = R"(
name: heavy
monte_carlo:
  samples: 400
  seed: 11
  perturbations:
    u0_mps: !Uniform {min: -0.1, max: 0.1}
    mass_kg: !Gaussian {mean: 0, stddev: 0.2}
)";

// The fields of a records row by header name.
std::map<std::string, std::string> Row(const std::vector<std::string>& lines, std::size_t i) {
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    return fields;
  };
  const std::vector<std::string> names = split(lines[0]), values = split(lines[i]);
  std::map<std::string, std::string> row;
  for (std::size_t k = 0; k < names.size(); ++k) row[names[k]] = k < values.size() ? values[k] : "";
  return row;
}

TEST(McInvalidSampleTest, NonPhysicalPlantsAreInvalidSamplesWithEmptyStateAndHeavyOnesCannotHover) {
  const Study study = LoadOrDie(kHeavyStudy);
  const std::string dir = TempDir("heavy");
  ASSERT_EQ(RunInto(study, dir, 2, 64).status.code, StatusCode::kOk);
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  ASSERT_EQ(lines.size(), 1u + 400u * study.controllers.size());
  int invalid = 0, cannot_hover = 0, solver_failures = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::map<std::string, std::string> row = Row(lines, i);
    const double d_mass = std::stod(row.at("d_mass_kg"));
    if (row.at("outcome") == "invalid_sample") {
      ++invalid;
      EXPECT_LE(0.235 + d_mass, 0.0) << lines[i];
      EXPECT_EQ(row.at("message").rfind("dispersed plant is not physical: plant.mass_kg = ", 0), 0u) << lines[i];
      EXPECT_NE(row.at("message").find("Violated constraint: mass_kg > 0"), std::string::npos) << lines[i];
      for (const char* column : {"time_s", "x_m", "z_m", "pitch_rad", "u_mps", "w_mps", "q_radps"}) {
        EXPECT_EQ(row.at(column), "") << column << " of " << lines[i];
      }
      EXPECT_EQ(row.at("success"), "0");
      EXPECT_EQ(row.at("steps"), "0");
    } else if (row.at("outcome") == "cannot_hover") {
      ++cannot_hover;
      EXPECT_GE(0.235 + d_mass, 1.8 * 0.235 * (1 - 1e-12)) << lines[i];
      EXPECT_NE(row.at("message").find("Violated constraint: max_thrust_ratio > 1"), std::string::npos) << lines[i];
      EXPECT_NE(row.at("message").find("flown anyway: it ended in "), std::string::npos) << lines[i];
      EXPECT_NE(row.at("time_s"), "");  // flown: a real end state
      EXPECT_GT(std::stoll(row.at("steps")), 0) << lines[i];
      EXPECT_EQ(row.at("success"), "0");
    } else {
      EXPECT_GT(0.235 + d_mass, 0.0) << lines[i];
      EXPECT_LT(0.235 + d_mass, 1.8 * 0.235) << lines[i];
      if (row.at("outcome") == "solver_failure") ++solver_failures;
    }
  }
  EXPECT_EQ(invalid % study.controllers.size(), 0u);  // the plant is the sample's: all variants at once
  EXPECT_GT(invalid, 0);
  EXPECT_GT(cannot_hover, 0);
  EXPECT_EQ(solver_failures, 0);
}

TEST(McInvalidSampleTest, RatesAreOverTheValidSamplesAndTheInvalidOnesAreReportedApart) {
  const Study study = LoadOrDie(kHeavyStudy);
  const std::string dir = TempDir("heavy_summary");
  const McOutcome result = RunInto(study, dir, 2, 64);
  ASSERT_EQ(result.status.code, StatusCode::kOk);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/records.csv"));
  std::set<std::string> invalid_samples;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::map<std::string, std::string> row = Row(lines, i);
    if (row.at("outcome") == "invalid_sample") invalid_samples.insert(row.at("sample"));
  }
  const std::int64_t invalid = static_cast<std::int64_t>(invalid_samples.size());
  ASSERT_GT(invalid, 0);
  EXPECT_EQ(summary.at("samples"), 400);
  EXPECT_EQ(summary.at("invalid_samples"), invalid);
  EXPECT_EQ(summary.at("valid_samples"), 400 - invalid);
  EXPECT_FALSE(summary.at("invalid").contains("samples"));  // failures.csv lists them
  EXPECT_EQ(summary.at("invalid").at("by_constraint").at("mass_kg > 0"), invalid);
  for (const nlohmann::json& v : summary.at("variants")) {
    const std::int64_t successes = v.at("successes");
    EXPECT_EQ(v.at("invalid_samples"), invalid);
    EXPECT_EQ(v.at("valid_samples"), 400 - invalid);
    EXPECT_EQ(v.at("success_rate").get<double>(), static_cast<double>(successes) / static_cast<double>(400 - invalid));
    const Interval cp = ClopperPearsonInterval(successes, 400 - invalid);
    EXPECT_EQ(v.at("clopper_pearson_95")[0].get<double>(), cp.lower);
    EXPECT_EQ(v.at("clopper_pearson_95")[1].get<double>(), cp.upper);
    EXPECT_EQ(v.at("outcomes").at("invalid_sample"), invalid);
    EXPECT_GT(v.at("outcomes").at("cannot_hover").get<std::int64_t>(), 0);
    EXPECT_FALSE(v.at("outcomes").contains("solver_failure"));
  }
  // failures.csv (header on its first line) lists each invalid sample once per controller as
  // invalid_sample, and no invalid sample as a failure without contact.
  const std::vector<std::string> failures = Lines(ReadFile(dir + "/failures.csv"));
  ASSERT_FALSE(failures.empty());
  EXPECT_EQ(failures[0], "sample,controller,outcome,criteria");
  std::map<std::string, int> invalid_rows;
  for (std::size_t i = 1; i < failures.size(); ++i) {
    const std::string& line = failures[i];
    const std::string sample = line.substr(0, line.find(','));
    const std::string criteria = line.substr(line.rfind(',') + 1);
    if (criteria == "invalid_sample") ++invalid_rows[sample];
    if (criteria == "no_contact") EXPECT_FALSE(invalid_samples.count(sample)) << line;
  }
  EXPECT_EQ(invalid_rows.size(), invalid_samples.size());
  for (const auto& [sample, rows] : invalid_rows) {
    EXPECT_TRUE(invalid_samples.count(sample)) << sample;
    EXPECT_EQ(rows, static_cast<int>(summary.at("variants").size())) << sample;
  }
  for (const nlohmann::json& p : summary.at("paired")) {
    const std::int64_t sum = p.at("both_succeed").get<std::int64_t>() + p.at("only_a").get<std::int64_t>() +
                             p.at("only_b").get<std::int64_t>() + p.at("neither").get<std::int64_t>();
    EXPECT_EQ(sum, 400 - invalid);
    EXPECT_EQ(p.at("invalid_samples"), invalid);
  }
  // The text states the invalid count beside every rate.
  const std::string text = result.summary_text;
  EXPECT_NE(text.find("invalid samples: " + std::to_string(invalid) + " of 400"), std::string::npos) << text;
  EXPECT_NE(text.find("valid = "), std::string::npos) << text;
  EXPECT_NE(text.find("(" + std::to_string(invalid) + " invalid)"), std::string::npos) << text;
}

TEST(McInvalidSampleTest, AResumeOverInvalidSamplesEndsIdenticalToAnUninterruptedRun) {
  const Study study = LoadOrDie(kHeavyStudy);
  const std::string reference = TempDir("heavy_ref"), dir = TempDir("heavy_resume");
  ASSERT_EQ(RunInto(study, reference, 2, 40).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, dir, 2, 40).status.code, StatusCode::kOk);
  // Keep the first three chunks (120 samples, invalid ones among them), tear the fourth.
  const std::uint64_t end_of_third = KeepThreeChunks(dir, 0, 100);
  ASSERT_NE(ReadFile(dir + "/records.csv").substr(0, end_of_third).find(",invalid_sample,"), std::string::npos);
  const McOutcome resumed = ResumeInto(study, dir, 40);
  ASSERT_EQ(resumed.status.code, StatusCode::kOk);
  EXPECT_EQ(resumed.resumed_from, 120u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

TEST(McInvalidSampleTest, ShardsWithInvalidSamplesMergeIntoTheSingleRunsFiles) {
  const Study study = LoadOrDie(kHeavyStudy);
  const std::string single = TempDir("heavy_single");
  ASSERT_EQ(RunInto(study, single, 2, 64).status.code, StatusCode::kOk);
  MergeOptions merge;
  for (int k = 1; k <= 2; ++k) {
    McFolderOptions options;
    options.folder.dir = TempDir("heavy_shard_" + std::to_string(k));
      options.run.control.block_size = 50;
    options.engine_version = "test";
    options.run.shard_index = k;
    options.run.shard_count = 2;
    ASSERT_EQ(RunStudy(study, options).status.code, StatusCode::kOk);
    merge.shard_dirs.push_back(options.folder.dir);
  }
  merge.out_dir = TempDir("heavy_merged");
  ASSERT_EQ(MergeShards(merge).status.code, StatusCode::kOk);
  EXPECT_EQ(ReadFile(single + "/records.csv"), ReadFile(merge.out_dir + "/records.csv"));
  const nlohmann::json a = nlohmann::json::parse(ReadFile(single + "/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(ReadFile(merge.out_dir + "/summary.json"));
  EXPECT_EQ(a.at("invalid"), b.at("invalid"));
  EXPECT_EQ(a.at("variants")[0].at("success_rate"), b.at("variants")[0].at("success_rate"));
}

// Records of a perch before invalid_sample (a solver_failure with zeros for the same sample) still
// load; a resume redoes them from the first such chunk, so the run ends as a fresh one would.
TEST(McInvalidSampleTest, OlderRecordsStillLoadAndAResumeRedoesTheirInvalidPlants) {
  const Study study = LoadOrDie(kHeavyStudy);
  const std::string reference = TempDir("older_ref"), dir = TempDir("older");
  ASSERT_EQ(RunInto(study, reference, 2, 40).status.code, StatusCode::kOk);
  ASSERT_EQ(RunInto(study, dir, 2, 40).status.code, StatusCode::kOk);
  // Rewrite chunk 2 (samples 40..79) as the old perch wrote it, fixing its checksum line.
  const std::string records = ReadFile(dir + "/records.csv");
  std::vector<std::string> chunks = ChunkLines(dir);
  const std::uint64_t begin = ParseChunkLine(chunks[2]).end, end = ParseChunkLine(chunks[3]).end;
  std::string old_rows;
  const std::string zeros = ",0,0,0,0,0,0,0";
  std::istringstream rows(records.substr(begin, end - begin));
  for (std::string line; std::getline(rows, line);) {
    const std::size_t at = line.find(",invalid_sample,0,,,,,,,");
    if (at != std::string::npos) {
      const std::size_t message = line.find("dispersed plant is not physical: ");
      ASSERT_NE(message, std::string::npos) << line;
      line = line.substr(0, at) + ",solver_failure,0" + zeros + line.substr(at + 24, message - at - 24) +
             "dispersed plant is invalid: vehicle.mass_kg = -0.1. Violated constraint: mass_kg > 0";
    }
    old_rows += line + "\n";
  }
  ASSERT_NE(old_rows, records.substr(begin, end - begin)) << "chunk 2 holds no invalid sample to rewrite";
  // The old rows parse.
  std::vector<RunResult> parsed;
  std::uint64_t parsed_samples = 0;
  std::string error;
  std::vector<PerturbationTarget> columns;
  ASSERT_TRUE(ParseRecordsHeader(Lines(records)[0], &columns).ok());
  ASSERT_TRUE(IsOk(ParseRecordRows(MakeRecordsLayout(study, columns), old_rows, 40, &parsed, &parsed_samples)));
  EXPECT_EQ(parsed_samples, 40u);
  EXPECT_TRUE(std::any_of(parsed.begin(), parsed.end(), IsPreInvalidSampleRecord));
  // A folder whose chunk 2 is old, cut after it: the resume redoes chunk 2 on.
  WriteFile(dir + "/records.csv", records.substr(0, begin) + old_rows);
  std::string manifest = chunks[0] + "\n" + chunks[1] + "\n" + chunks[2] + "\n";
  char line[128];
  std::snprintf(line, sizeof(line), "chunk 40 40 %llu %016llx\n",
                static_cast<unsigned long long>(begin + old_rows.size()),
                static_cast<unsigned long long>(Fnv1a64(old_rows)));
  manifest += line;
  WriteFile(dir + "/records.chunks", manifest);
  std::filesystem::remove(dir + "/summary.json");
  const McOutcome resumed = ResumeInto(study, dir, 40);
  ASSERT_EQ(resumed.status.code, StatusCode::kOk);
  EXPECT_EQ(resumed.resumed_from, 40u);
  EXPECT_EQ(ReadFile(reference + "/records.csv"), ReadFile(dir + "/records.csv"));
  EXPECT_EQ(ReadFile(reference + "/summary.json"), ReadFile(dir + "/summary.json"));
}

}  // namespace
}  // namespace perch
