// A JSON document written element by element (reports/files/streamed_file.h) holds the bytes of
// its whole dump, at indent 1 and 2, with nested objects and arrays and with no element; and the
// streamed file holds what was appended once committed.
#include "reports/files/streamed_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace perch {
namespace {

std::string Streamed(nlohmann::json document, const std::string& key, int indent) {
  const nlohmann::json elements = document[key];
  document[key] = nlohmann::json::array();
  std::string before, after;
  SplitAtEmptyArray(document, key, indent, &before, &after);
  std::string text = before + (elements.empty() ? "[]" : "");
  for (std::size_t i = 0; i < elements.size(); ++i) text += TopLevelArrayElement(elements[i], indent, i, elements.size());
  return text + after;
}

TEST(StreamedFileTest, ElementByElementIsTheWholeDump) {
  const nlohmann::json row = {{"case", "A"}, {"margins", {{"a", 1.5}, {"b", nullptr}}}, {"list", {1, 2, {3, 4}}},
                              {"empty", nlohmann::json::array()}};
  nlohmann::json document = {{"plan", {{"x", 1}}}, {"results", {row, row, row}}, {"study", "s"}, {"z", {1, 2}}};
  for (int indent : {1, 2}) {
    EXPECT_EQ(Streamed(document, "results", indent), document.dump(indent)) << indent;
    EXPECT_EQ(Streamed(document, "z", indent), document.dump(indent)) << indent;
  }
  document["results"] = nlohmann::json::array();
  EXPECT_EQ(Streamed(document, "results", 2), document.dump(2));
}

TEST(StreamedFileTest, TheFileHoldsWhatWasAppended) {
  const std::string path = ::testing::TempDir() + "/streamed_file_test.txt";
  StreamedFile file;
  ASSERT_TRUE(file.Open(path).ok());
  std::string expected;
  for (int i = 0; i < 100000; ++i) {
    const std::string line = "row " + std::to_string(i) + "\n";
    expected += line;
    ASSERT_TRUE(file.Append(line).ok());
  }
  ASSERT_TRUE(file.Commit().ok());
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), expected);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace perch
