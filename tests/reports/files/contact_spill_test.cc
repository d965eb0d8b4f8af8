// contacts.bin: records written block by block read back as the scan of the contact envelope, cut
// back on a resume, refused when they are not this run's; failures.csv from it, header first.
#include "reports/files/contact_spill.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/status_testing.h"

#include "engine/mc_summary.h"
#include "engine/study/study_reader.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

constexpr const char* kTwoControllers = R"(
name: spill
controllers:
  - {name: A, type: gtc}
  - {name: B, type: mod}
cases:
  - {name: only}
)";

std::string TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "perch_spill.XXXXXX").string();
  return ::mkdtemp(pattern.data());
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Sample j: A makes contact at U = j (failing the pitch criterion when j is odd), B never does.
std::vector<RunResult> Block(std::uint64_t first, std::uint64_t samples) {
  std::vector<RunResult> results(2 * samples);
  for (std::uint64_t j = 0; j < samples; ++j) {
    RunResult& a = results[2 * j];
    a.outcome.kind = OutcomeKind::kContact;
    a.outcome.state[kU] = static_cast<double>(first + j);
    a.outcome.time_s = 0.5;
    a.verdict.contact = true;
    a.verdict.margins.fill(1.0);
    if ((first + j) % 2 == 1) a.verdict.margins[static_cast<std::size_t>(Criterion::kPitch)] = -0.1;
    a.verdict.success = (first + j) % 2 == 0;
    results[2 * j + 1].outcome.kind = OutcomeKind::kTimeout;
  }
  return results;
}

TEST(ContactSpillTest, RecordsScanAsTheEnvelopeAndListTheFailures) {
  const std::string dir = TempDir(), path = dir + "/" + kContactsFileName;
  ContactSpill spill;
  std::string error, bytes;
  ASSERT_TRUE(IsOk(spill.Create(path, 0, 2)));
  for (std::uint64_t first : {0u, 3u}) {
    bytes.clear();
    EncodeContactRecords(Block(first, 3), &bytes);
    EXPECT_EQ(bytes.size(), 6 * kContactRecordBytes);
    ASSERT_TRUE(IsOk(spill.Append(bytes)));
  }
  ASSERT_TRUE(IsOk(spill.Close()));
  EXPECT_EQ(std::filesystem::file_size(path), kContactHeaderBytes + 12 * kContactRecordBytes);

  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "spill.yaml", &study)));
  McSummary summary(study);
  summary.Add(Block(0, 6));
  ASSERT_TRUE(IsOk(summary.SetContactEnvelopes(ContactScan(path, 2))));
  const Envelope& u = summary.envelope(0)[static_cast<std::size_t>(ContactQuantity::kU)];
  EXPECT_EQ(u.count, 6);
  EXPECT_EQ(u.min, 0.0);
  EXPECT_EQ(u.max, 5.0);
  EXPECT_EQ(u.quantiles[2].value, 2.5);  // the median of 0..5
  EXPECT_EQ(summary.envelope(1)[0].count, 0);

  std::uint64_t rows = 0;
  ASSERT_TRUE(IsOk(WriteFailuresCsv(path, study, dir + "/" + kFailuresFileName, &rows)));
  EXPECT_EQ(rows, 9u);  // A's three odd samples, B's six
  const std::string csv = ReadAll(dir + "/" + kFailuresFileName);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "sample,controller,outcome,criteria");
  EXPECT_THAT(csv, HasSubstr("\n0,B,timeout,no_contact\n1,A,contact,pitch\n1,B,timeout,no_contact\n"));
  std::filesystem::remove_all(dir);
}

TEST(ContactSpillTest, ReopenCutsBackToTheIntactSamplesAndRefusesAnotherRun) {
  const std::string dir = TempDir(), path = dir + "/" + kContactsFileName;
  std::string error, bytes;
  {
    ContactSpill spill;
    ASSERT_TRUE(IsOk(spill.Create(path, 10, 2)));
    EncodeContactRecords(Block(10, 4), &bytes);
    ASSERT_TRUE(IsOk(spill.Append(bytes)));
    ASSERT_TRUE(IsOk(spill.Close()));
  }
  {
    ContactSpill spill;
    ASSERT_TRUE(IsOk(spill.Reopen(path, 10, 2, 12)));  // samples 10, 11 kept
    ASSERT_TRUE(IsOk(spill.Close()));
  }
  EXPECT_EQ(std::filesystem::file_size(path), kContactHeaderBytes + 4 * kContactRecordBytes);
  ContactSpill spill;
  EXPECT_TRUE(IsBadInput(spill.Reopen(path, 10, 2, 20), &error));
  EXPECT_EQ(error, path + ": holds records of samples from 10 for 2 samples, expected from 10 for at least 10");
  ContactSpillReader reader;
  std::uint64_t first = 0, records = 0;
  EXPECT_TRUE(IsBadInput(reader.Open(path, 3, &first, &records), &error));
  EXPECT_EQ(error, path + ": records of 2 controllers of 56 bytes, expected 3 of 56");
  std::ofstream(dir + "/other.bin") << "not perch's";
  ContactSpillReader other;
  EXPECT_TRUE(IsBadInput(other.Open(dir + "/other.bin", 2, &first, &records), &error));
  EXPECT_THAT(error, HasSubstr("not a perch contacts file"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace perch
