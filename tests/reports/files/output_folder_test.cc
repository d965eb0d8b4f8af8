// reports/files/output_folder.h: the manifest (--force removes exactly its entries), the fallback for a
// folder of an older perch, the lock, the path checks and the single-file checks.
#include "reports/files/output_folder.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tests/status_testing.h"

namespace perch {
namespace {

namespace fs = std::filesystem;

std::string Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("perch_output_folder_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir.string();
}

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

OutputFolderOptions At(const std::string& dir, bool force = false) {
  OutputFolderOptions options;
  options.dir = dir;
  options.command = "test";
  options.force = force;
  return options;
}

TEST(OutputFolderTest, ForceRemovesTheManifestsEntriesAndNothingElse) {
  const std::string dir = Fresh("force");
  {
    OutputFolder folder;
    ASSERT_TRUE(folder.Open(At(dir)).ok());
    std::string error;
    ASSERT_TRUE(IsOk(folder.WriteFile("summary.json", "{}\n")));
    ASSERT_TRUE(IsOk(folder.MakeFolder("figures")));
    ASSERT_TRUE(IsOk(folder.WriteFile("figures/a.png", "png")));
  }
  Write(dir + "/figures/mine.png", "the user's");
  Write(dir + "/notes.txt", "the user's");
  Write(dir + "/summary.json.tmp.99", "a killed writer's temporary");
  OutputFolder refused;
  const Status not_empty = refused.Open(At(dir));
  EXPECT_EQ(not_empty.code, StatusCode::kBadInput);
  EXPECT_NE(not_empty.message.find("--force"), std::string::npos) << not_empty.message;
  OutputFolder forced;
  ASSERT_TRUE(forced.Open(At(dir, true)).ok());
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json.tmp.99"));
  EXPECT_FALSE(fs::exists(dir + "/figures/a.png"));
  EXPECT_EQ(Read(dir + "/figures/mine.png"), "the user's");
  EXPECT_EQ(Read(dir + "/notes.txt"), "the user's");
  EXPECT_FALSE(forced.HoldsOnlyPerchFiles());
  // perch never replaces a file the manifest does not list.
  std::string error;
  EXPECT_TRUE(IsBadInput(forced.WriteFile("notes.txt", "perch's"), &error));  // the user's file: exit 2
  EXPECT_NE(error.find("perch did not write it"), std::string::npos) << error;
  EXPECT_EQ(Read(dir + "/notes.txt"), "the user's");
  fs::remove_all(dir);
}

TEST(OutputFolderTest, ForceNeverFollowsASymlinkOutOfTheFolder) {
  const std::string dir = Fresh("symlinked");
  {
    OutputFolder folder;
    ASSERT_TRUE(folder.Open(At(dir)).ok());
    std::string error;
    ASSERT_TRUE(IsOk(folder.MakeFolder("figures")));
    ASSERT_TRUE(IsOk(folder.WriteFile("figures/a.png", "png")));
  }
  fs::remove_all(dir + "/figures");
  Write(dir + "_elsewhere/a.png", "not in the folder");
  fs::create_directory_symlink(dir + "_elsewhere", dir + "/figures");
  OutputFolder forced;
  ASSERT_TRUE(forced.Open(At(dir, true)).ok());
  EXPECT_EQ(Read(dir + "_elsewhere/a.png"), "not in the folder");
  fs::remove_all(dir);
  fs::remove_all(dir + "_elsewhere");
}

TEST(OutputFolderTest, AFolderOfAnOlderPerchKeepsEverythingButItsFixedNames) {
  const std::string dir = Fresh("legacy");
  Write(dir + "/records.csv", "old");
  Write(dir + "/sweep.json", "{\"complete\": true}");
  Write(dir + "/figures/hist.png", "old report");
  Write(dir + "/mine.csv", "the user's");
  OutputFolder folder;
  ASSERT_TRUE(folder.Open(At(dir, true)).ok());
  EXPECT_FALSE(fs::exists(dir + "/records.csv"));
  EXPECT_FALSE(fs::exists(dir + "/sweep.json"));
  EXPECT_FALSE(fs::exists(dir + "/figures"));
  EXPECT_EQ(Read(dir + "/mine.csv"), "the user's");
  fs::remove_all(dir);
}

TEST(OutputFolderTest, ASecondWriterIsRefusedNamingTheHolder) {
  const std::string dir = Fresh("lock");
  OutputFolder first;
  ASSERT_TRUE(first.Open(At(dir)).ok());
  OutputFolderOptions again = At(dir);
  again.resume = true;
  OutputFolder second;
  const Status held = second.Open(again);
  EXPECT_EQ(held.code, StatusCode::kFailure);
  EXPECT_NE(held.message.find(std::to_string(getpid())), std::string::npos) << held.message;
  fs::remove_all(dir);
}

TEST(OutputFolderTest, PathsThatAreNotFoldersOrAreInputsAreRefused) {
  const std::string dir = Fresh("paths");
  fs::create_directories(dir + "/input");
  Write(dir + "/file", "x");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_symlink(dir + "/nowhere", dir + "/dangling");
  for (const std::string& bad : {std::string(), dir + "/file", dir + "/fifo", dir + "/dangling"}) {
    OutputFolder folder;
    EXPECT_EQ(folder.Open(At(bad)).code, StatusCode::kBadInput) << bad;
  }
  for (const std::string& out : {dir + "/input", dir + "/input/sub", dir, dir + "/./input/../input"}) {
    OutputFolderOptions options = At(out, true);
    options.inputs = {dir + "/input"};
    OutputFolder folder;
    EXPECT_EQ(folder.Open(options).code, StatusCode::kBadInput) << out;
  }
  OutputFolderOptions both = At(dir + "/new", true);
  both.resume = true;
  OutputFolder folder;
  EXPECT_EQ(folder.Open(both).code, StatusCode::kBadInput);
  EXPECT_FALSE(fs::exists(dir + "/new"));
  fs::remove_all(dir);
}

TEST(OutputFileTest, SpecialFilesInputsAndFilesPerchDidNotWriteAreRefused) {
  const std::string dir = Fresh("files");
  const std::string trace = "time_s,x_m\n";  // a trace's header: its first line is its signature
  Write(dir + "/perch.csv", trace + "0\n");
  Write(dir + "/theirs.csv", "a,b\n");
  Write(dir + "/study.yaml", "name: x\n");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_symlink(dir + "/perch.csv", dir + "/link.csv");
  const std::string sig = FileSignature(trace);
  EXPECT_TRUE(CheckOutputFile(dir + "/perch.csv", "--out", {}, false, sig).ok());
  EXPECT_TRUE(CheckOutputFile(dir + "/new.csv", "--out", {}, false, sig).ok());
  EXPECT_EQ(CheckOutputFile(dir + "/theirs.csv", "--out", {}, false, sig).code, StatusCode::kBadInput);
  EXPECT_TRUE(CheckOutputFile(dir + "/theirs.csv", "--out", {}, true, sig).ok());
  for (const char* bad : {"/fifo", "/link.csv", ""}) {
    EXPECT_EQ(CheckOutputFile(dir + bad, "--out", {}, true, sig).code, StatusCode::kBadInput) << bad;
  }
  EXPECT_EQ(CheckOutputFile(dir + "/study.yaml", "--out", {dir + "/study.yaml"}, true, sig).code,
            StatusCode::kBadInput);
  EXPECT_EQ(CheckOutputFile("", "--out", {}, true, sig).code, StatusCode::kBadInput);
  // JSON: the first key is the signature, not the "{".
  EXPECT_EQ(FileSignature("{\n  \"checksum\": \"abc\",\n"), "{\n  \"checksum\":");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace perch
