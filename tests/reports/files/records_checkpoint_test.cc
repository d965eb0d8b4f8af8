// reports/files/records_checkpoint.h with both encodings: the chunks read back as written, a torn last
// chunk (half a CSV row, or half a zstd frame) is cut on resume, a records.csv.zst is one zstd
// stream of the CSV, and a folder of records schema 1 (an older perch) is refused with what to do.
#include "reports/files/records_checkpoint.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "reports/files/zstd_frames.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string FreshDir(const std::string& name) {
  char pattern[] = "/tmp/perch_checkpoint_test.XXXXXX";
  const std::string dir = std::string(::mkdtemp(pattern)) + "/" + name;
  fs::create_directories(dir);
  return dir;
}

constexpr const char* kHeader = "sample,value\n";

std::string Rows(std::uint64_t first, std::uint64_t n) {
  std::string rows;
  for (std::uint64_t s = first; s < first + n; ++s) rows += std::to_string(s) + "," + std::to_string(s * s) + "\n";
  return rows;
}

// Three chunks of 10 samples.
void WriteThreeChunks(const std::string& dir, const std::string& identity) {
  RecordsCheckpoint checkpoint;
  std::string error;
  ASSERT_TRUE(IsOk(checkpoint.Create(dir, kHeader, identity, 0)));
  for (std::uint64_t first : {0, 10, 20}) ASSERT_TRUE(IsOk(checkpoint.Append(first, 10, Rows(first, 10))));
  ASSERT_TRUE(IsOk(checkpoint.Close()));
}

// The message of ReadCheckpointedRecords on `dir`, which must refuse it as bad input.
std::string MergeRefusal(const std::string& dir) {
  std::string identity, error;
  std::uint64_t end = 0;
  EXPECT_TRUE(IsBadInput(
      ReadCheckpointedRecords(
          dir, kHeader, [](std::uint64_t, std::uint64_t, std::string_view) { return true; }, &identity, &end),
      &error));
  return error;
}

class CheckpointEncodingTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckpointEncodingTest, ATornLastChunkIsCutAndTheRestVisited) {
  const std::string identity = "config=x first=0 end=40" + GetParam();
  const bool compressed = RecordsFormatOf(identity) == RecordsFormat::kCsvZst;
  const std::string dir = FreshDir(compressed ? "zst" : "csv");
  WriteThreeChunks(dir, identity);
  const std::string file = dir + "/" + RecordsFileName(RecordsFormatOf(identity));
  const std::string whole = Slurp(file);
  std::string text, error;
  if (compressed) {
    const Status decompressed = DecompressFrames(whole, &text);
    ASSERT_TRUE(decompressed.ok()) << decompressed.message;
  } else {
    text = whole;
  }
  EXPECT_EQ(text, kHeader + Rows(0, 30));  // one stream: the header, then the rows in order
  // A kill inside the third chunk: its manifest line is gone and half its bytes are on disk.
  std::string manifest = Slurp(dir + "/records.chunks");
  manifest = manifest.substr(0, manifest.rfind("chunk "));
  std::ofstream(dir + "/records.chunks", std::ios::binary | std::ios::trunc) << manifest;
  const std::uint64_t size = fs::file_size(file);
  ASSERT_EQ(::truncate(file.c_str(), static_cast<off_t>(size - 7)), 0);
  RecordsCheckpoint checkpoint;
  std::string visited;
  std::uint64_t next = 0, dropped = 0;
  ASSERT_TRUE(IsOk(checkpoint.Resume(
      dir, kHeader, identity, 0,
      [&](std::uint64_t, std::uint64_t, std::string_view rows) {
        visited += rows;
        return true;
      },
      &next, &dropped)));
  EXPECT_EQ(next, 20u);
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(visited, Rows(0, 20));
  ASSERT_TRUE(IsOk(checkpoint.Append(20, 10, Rows(20, 10))));
  ASSERT_TRUE(IsOk(checkpoint.Close()));
  EXPECT_EQ(Slurp(file), whole);  // byte for byte what the uninterrupted run wrote
  fs::remove_all(fs::path(dir).parent_path());
}

INSTANTIATE_TEST_SUITE_P(Encodings, CheckpointEncodingTest, ::testing::Values("", " records=csv.zst"));

TEST(CheckpointVersionTest, AFolderOfAnOlderPerchIsRefusedWithWhatToDo) {
  const std::string dir = FreshDir("old");
  std::ofstream(dir + "/records.chunks") << "# perch records.chunks 1: the chunks of records.csv ...\nrun config=x\n";
  std::ofstream(dir + "/records.csv") << "# perch records, schema 1; ...\n" << kHeader;
  std::string error;
  EXPECT_TRUE(IsBadInput(CheckRecordsVersion(dir), &error));
  EXPECT_NE(error.find("older perch"), std::string::npos) << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;
  RecordsCheckpoint checkpoint;
  std::uint64_t next = 0, dropped = 0;
  EXPECT_TRUE(IsBadInput(checkpoint.Resume(
                             dir, kHeader, "config=x", 0,
                             [](std::uint64_t, std::uint64_t, std::string_view) { return true; }, &next, &dropped),
                         &error));
  EXPECT_NE(error.find("older perch"), std::string::npos) << error;
  error = MergeRefusal(dir);
  EXPECT_NE(error.find("older perch"), std::string::npos) << error;
  fs::remove_all(fs::path(dir).parent_path());
}

// A version this perch does not know is a newer perch's, never "an older perch" (issue 25 item 12).
TEST(CheckpointVersionTest, AFolderOfANewerPerchIsCalledNewerWithBothVersions) {
  const std::string dir = FreshDir("newer");
  std::ofstream(dir + "/records.chunks") << "# perch records.chunks 3: the chunks of records.csv ...\nrun config=x\n";
  std::ofstream(dir + "/records.csv") << kHeader;
  std::string error;
  EXPECT_TRUE(IsBadInput(CheckRecordsVersion(dir), &error));
  EXPECT_NE(error.find("written by a newer perch (version 3; this perch reads up to " +
                       std::to_string(kChunksVersion) + ")"),
            std::string::npos)
      << error;
  EXPECT_EQ(error.find("older"), std::string::npos) << error;
  error = MergeRefusal(dir);
  EXPECT_NE(error.find("newer perch (version 3"), std::string::npos) << error;
  // Version 20 starts with "2" but is not version 2.
  std::ofstream(dir + "/records.chunks", std::ios::trunc) << "# perch records.chunks 20: ...\nrun config=x\n";
  EXPECT_TRUE(IsBadInput(CheckRecordsVersion(dir), &error));
  EXPECT_NE(error.find("newer perch (version 20;"), std::string::npos) << error;
  fs::remove_all(fs::path(dir).parent_path());
}

// A records.csv.zst cut inside its header frame is truncated, not a study with other columns.
TEST(CheckpointHeaderTest, ATruncatedZstdHeaderFrameIsCalledTruncated) {
  const std::string identity = "config=x first=0 end=40 records=csv.zst";
  const std::string dir = FreshDir("zst_header");
  WriteThreeChunks(dir, identity);
  const std::string file = dir + "/records.csv.zst";
  ASSERT_EQ(::truncate(file.c_str(), static_cast<off_t>(CompressFrame(kHeader).size() - 3)), 0);
  std::string error = MergeRefusal(dir);
  EXPECT_NE(error.find(file + ": truncated or damaged"), std::string::npos) << error;
  EXPECT_EQ(error.find("perturbation columns"), std::string::npos) << error;
  // A whole header frame of other columns is still called that.
  std::ofstream(file, std::ios::binary | std::ios::trunc) << CompressFrame("sample,other\n");
  error = MergeRefusal(dir);
  EXPECT_NE(error.find("header differs"), std::string::npos) << error;
  fs::remove_all(fs::path(dir).parent_path());
}

// A word that only the folder's run line has (records=csv.zst, resumed as csv) is named with both values.
TEST(CheckpointIdentityTest, AWordPresentOnOneSideOnlyIsNamedWithBothValues) {
  const IdentityChange change = FirstIdentityChange("config=x end=40 records=csv.zst", "config=x end=40");
  EXPECT_EQ(change.key, "records");
  EXPECT_EQ(change.before, "csv.zst");
  EXPECT_EQ(change.now, "");
  EXPECT_EQ(FirstIdentityChange("config=x end=40", "config=x end=40").key, "");
  const std::string dir = FreshDir("identity");
  WriteThreeChunks(dir, "config=x first=0 end=40 records=csv.zst");
  RecordsCheckpoint checkpoint;
  std::uint64_t next = 0, dropped = 0;
  std::string error;
  EXPECT_TRUE(IsBadInput(checkpoint.Resume(
                             dir, kHeader, "config=x first=0 end=40", 0,
                             [](std::uint64_t, std::uint64_t, std::string_view) { return true; }, &next, &dropped),
                         &error));
  EXPECT_NE(error.find("started with records = csv.zst, this run has records = (none)"), std::string::npos) << error;
  fs::remove_all(fs::path(dir).parent_path());
}

TEST(ZstdFramesTest, LinesReadAcrossFramesAndATornFrameIsNotAWholeFrame) {
  const std::string frames = CompressFrame("a,b\n1,") + CompressFrame("2\n3,4\n");
  const std::string dir = FreshDir("lines");
  std::ofstream(dir + "/t.csv.zst", std::ios::binary) << frames;
  CsvLineReader reader;
  ASSERT_TRUE(reader.Open(dir + "/t.csv.zst"));
  std::string line, all;
  while (reader.ReadLine(&line)) all += line + "|";
  EXPECT_EQ(all, "a,b|1,2|3,4|");
  std::string out;
  EXPECT_EQ(DecompressFrames(std::string_view(frames).substr(0, frames.size() - 3), &out).code, StatusCode::kBadInput);
  EXPECT_EQ(FirstFrameSize(std::string_view(frames).substr(0, 5)), 0u);
  fs::remove_all(fs::path(dir).parent_path());
}

}  // namespace
}  // namespace perch
