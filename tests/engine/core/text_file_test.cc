// Whole-file reading: the bytes exactly (binary, NUL included), a missing file told apart, and
// nothing but a regular file within the size limit read (a FIFO or /dev/zero must neither hang nor
// exhaust memory), with the caller's text left alone.
#include "engine/core/text_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace perch {
namespace {

class TextFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/perch_text_file_test.XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = dir_ + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
    return path;
  }
  std::string dir_;
};

TEST_F(TextFileTest, ReadsEveryByte) {
  const std::string bytes("line 1\r\nzero \0 byte\n", 20);
  const std::string path = Write("file.bin", bytes);
  std::string text = "old";
  EXPECT_EQ(ReadFile(path, kStudyFileLimitBytes, &text), FileRead::kOk);
  EXPECT_EQ(text, bytes);
}

TEST_F(TextFileTest, AMissingFileIsCannotOpenAndLeavesTheTextAlone) {
  std::string text = "old";
  EXPECT_EQ(ReadFile("/nonexistent/perch/file.yaml", kStudyFileLimitBytes, &text), FileRead::kCannotOpen);
  EXPECT_FALSE(ReadWholeFile("/nonexistent/perch/file.yaml", kStudyFileLimitBytes, &text));
  EXPECT_EQ(text, "old");
  EXPECT_EQ(FileReadMessage(FileRead::kCannotOpen, "/nonexistent/perch/file.yaml", kStudyFileLimitBytes),
            "/nonexistent/perch/file.yaml: no such file");
}

TEST_F(TextFileTest, AFifoIsRefusedWithoutWaitingForAWriter) {
  const std::string path = dir_ + "/fifo";
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  std::string text = "old";
  EXPECT_EQ(ReadFile(path, kStudyFileLimitBytes, &text), FileRead::kNotRegular);  // returns: no writer awaited
  EXPECT_EQ(text, "old");
  EXPECT_EQ(FileReadMessage(FileRead::kNotRegular, path, kStudyFileLimitBytes),
            path + ": is a FIFO (named pipe). Expected a regular file");
  EXPECT_EQ(CheckRegularFile(path), FileRead::kNotRegular);
}

TEST_F(TextFileTest, ADeviceAndAFolderAreRefused) {
  std::string text = "old";
  EXPECT_EQ(ReadFile("/dev/urandom", kDataFileLimitBytes, &text), FileRead::kNotRegular);  // endless, like /dev/zero
  EXPECT_EQ(FileReadMessage(FileRead::kNotRegular, "/dev/urandom", kDataFileLimitBytes),
            "/dev/urandom: is a character device. Expected a regular file");
  EXPECT_EQ(ReadFile(dir_, kDataFileLimitBytes, &text), FileRead::kNotRegular);
  EXPECT_EQ(FileReadMessage(FileRead::kNotRegular, dir_, kDataFileLimitBytes),
            dir_ + ": is a folder. Expected a regular file");
  EXPECT_EQ(text, "old");
}

TEST_F(TextFileTest, AFileAboveTheLimitIsRefusedBeforeItIsRead) {
  const std::string path = Write("big.yaml", std::string(101, 'x'));
  std::string text = "old";
  EXPECT_EQ(ReadFile(path, 100, &text), FileRead::kTooLarge);
  EXPECT_EQ(text, "old");
  EXPECT_EQ(ReadFile(path, 101, &text), FileRead::kOk);
  EXPECT_EQ(text.size(), 101u);
  EXPECT_EQ(FileReadMessage(FileRead::kTooLarge, path, kStudyFileLimitBytes),
            path + ": larger than 64 MiB, the limit for this file. Expected a file of at most 64 MiB");
  // A sparse file of 64 MiB + 1 byte: refused from its size alone.
  const std::string sparse = dir_ + "/sparse.yaml";
  std::filesystem::resize_file(Write("sparse.yaml", ""), kStudyFileLimitBytes + 1);
  EXPECT_EQ(ReadFile(sparse, kStudyFileLimitBytes, &text), FileRead::kTooLarge);
  EXPECT_EQ(kDataFileLimitBytes, std::uint64_t{4} * 1024 * 1024 * 1024);
}

}  // namespace
}  // namespace perch
