// The cases file's memory bound (engine/study/cases_file.h, issue 25 item 4): a file whose lines
// would not fit a stated budget is refused before a row is parsed, with the estimate in the message;
// one that fits is read; and a row's lasting cost stays under the documented bytes.
#include "engine/study/cases_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

class CasesFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("perch_cases_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream csv(dir_ / "cases.csv");
    csv << "name,u0_mps,z0_m\n";
    for (int i = 0; i < 1000; ++i) csv << "c" << i << "," << (i % 20) * 0.01 - 0.1 << ",0.001\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path() const { return (dir_ / "cases.csv").string(); }
  std::filesystem::path dir_;
};

TEST_F(CasesFileTest, AFileTooLargeForTheBudgetIsRefusedWithItsEstimate) {
  std::vector<Case> cases;
  std::string hash;
  const std::uint64_t bytes = std::filesystem::file_size(Path());
  const std::uint64_t estimate = bytes + 1002 * kCasesFileBytesPerRow;  // 1001 lines and the empty last one
  const Status refused = ReadCasesFile(Path(), "cases.csv", &cases, &hash, std::uint64_t{1} << 20);
  EXPECT_EQ(refused.code, StatusCode::kBadInput);
  EXPECT_THAT(refused.message, HasSubstr("cases.csv: the cases file's 1002 lines needs about"));
  EXPECT_THAT(refused.message, HasSubstr("(" + std::to_string(estimate) + " bytes)"));
  EXPECT_THAT(refused.message, HasSubstr("memory budget of 1.0 MiB (1048576 bytes)"));
  EXPECT_TRUE(cases.empty());
  EXPECT_TRUE(IsOk(ReadCasesFile(Path(), "cases.csv", &cases, &hash, estimate)));
  EXPECT_EQ(cases.size(), 1000u);
}

// What a loaded study keeps per row: the Case and its lines in the resolved study (the rest, the
// duplicate check's set, lives only while loading and is allowed for in the same bound).
TEST_F(CasesFileTest, WhatALoadedStudyKeepsPerRowStaysWithinTheDocumentedBound) {
  std::ofstream(dir_ / "s.yaml") << "name: cf\ncontrollers: [{name: GTC, type: gtc}]\ncases_file: cases.csv\n";
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromFile((dir_ / "s.yaml").string(), &study)));
  ASSERT_EQ(study.cases.size(), 1000u);
  std::uint64_t bytes = study.cases.capacity() * sizeof(Case) + study.resolved_yaml.capacity();
  for (const Case& c : study.cases) bytes += c.name.capacity() > 15 ? c.name.capacity() + 1 : 0;
  EXPECT_LE(bytes, 1000 * kCasesFileBytesPerRow / 2) << bytes;
}

}  // namespace
}  // namespace perch
