// Whole-file reading: the bytes exactly (binary, NUL included), and a missing file told apart,
// with the caller's text left alone.
#include "engine/core/text_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace perch {
namespace {

TEST(TextFileTest, ReadsEveryByte) {
  const std::string path = (std::filesystem::temp_directory_path() / "perch_text_file_test.bin").string();
  const std::string bytes("line 1\r\nzero \0 byte\n", 20);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  std::string text = "old";
  EXPECT_EQ(ReadFile(path, &text), FileRead::kOk);
  EXPECT_EQ(text, bytes);
  std::filesystem::remove(path);
}

TEST(TextFileTest, AMissingFileIsCannotOpenAndLeavesTheTextAlone) {
  std::string text = "old";
  EXPECT_EQ(ReadFile("/nonexistent/perch/file.yaml", &text), FileRead::kCannotOpen);
  EXPECT_FALSE(ReadWholeFile("/nonexistent/perch/file.yaml", &text));
  EXPECT_EQ(text, "old");
}

}  // namespace
}  // namespace perch
