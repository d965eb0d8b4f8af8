// summary.json and the printed summary on a synthetic tally: a paired McNemar p-value that
// underflows double is stored with its log10 and printed as "p < 1e-300 (log10 p = ...)", not "0".
#include "reports/forms/summary_report.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kTwoControllers = R"(
name: paired
controllers:
  - {name: A, type: gtc}
  - {name: B, type: mod}
cases:
  - {name: only}
)";

// `samples` samples where A succeeds and B fails (no contact), added to a summary of the study.
void AddDiscordant(std::int64_t samples, McSummary* summary) {
  std::vector<RunResult> block(2 * static_cast<std::size_t>(samples));
  for (std::size_t j = 0; j < static_cast<std::size_t>(samples); ++j) {
    RunResult& a = block[2 * j];
    a.outcome.kind = OutcomeKind::kContact;
    a.verdict.contact = true;
    a.verdict.success = true;
    block[2 * j + 1].outcome.kind = OutcomeKind::kTimeout;
  }
  summary->Add(block);
  // A's contacts all at the zero state: the envelope from a scan of them (contacts.bin's role).
  const RepeatableScan scan = [samples](const StreamChunkVisitor& visit) {
    const std::vector<double> zeros(static_cast<std::size_t>(samples), 0.0);
    for (std::size_t q = 0; q < kContactQuantityCount; ++q) visit(ContactStream(0, q), zeros);
    return Status::Ok();
  };
  ASSERT_TRUE(IsOk(summary->SetContactEnvelopes(scan)));
}

TEST(SummaryReportTest, UnderflowingMcNemarPKeepsItsLog10) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "paired.yaml", &study)));
  McSummary summary(study);
  AddDiscordant(1100, &summary);  // P(X >= 1100 | n = 1100) = 2^-1100 ~ 7e-332: 0 in double
  const nlohmann::json doc = SummaryJson(summary, SummaryProvenance{});
  const nlohmann::json& pair = doc["paired"][0];
  EXPECT_EQ(pair["mcnemar_p_a_better"].get<double>(), 0.0);
  EXPECT_NEAR(pair["mcnemar_log10_p_a_better"].get<double>(), -1100.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(pair["mcnemar_log10_p_two_sided"].get<double>(), -1099.0 * std::log10(2.0), 1e-9);
  EXPECT_EQ(pair["mcnemar_log10_p_b_better"].get<double>(), 0.0);

  const std::string text = SummaryText(summary);
  EXPECT_THAT(text, HasSubstr("McNemar exact p < 1e-300 (log10 p = -330.8) (two-sided)"));
  EXPECT_THAT(text, Not(HasSubstr("p = 0 ")));
  // Counts only: the 1100 runs of B that failed are failures.csv's rows, not listed here.
  EXPECT_EQ(doc["failures"]["rows"], 1100);
  EXPECT_EQ(doc["variants"][1]["no_contact"], 1100);
  EXPECT_FALSE(doc["variants"][1].contains("failing_samples"));
  EXPECT_EQ(doc["variants"][0]["contact_envelope"]["u_mps"]["count"], 1100);
}

TEST(SummaryReportTest, TheEnvelopeNeedsItsScan) {
  Study study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "paired.yaml", &study)));
  McSummary summary(study);
  std::vector<RunResult> block(2);
  block[0].outcome.kind = OutcomeKind::kContact;
  block[0].verdict.contact = true;
  summary.Add(block);
  EXPECT_THROW(SummaryJson(summary, SummaryProvenance{}), std::logic_error);
  // A scan that misses A's contact is refused by name.
  const RepeatableScan empty = [](const StreamChunkVisitor&) { return Status::Ok(); };
  const Status status = summary.SetContactEnvelopes(empty);
  EXPECT_FALSE(IsOk(status));
  EXPECT_THAT(status.message, HasSubstr("A u_mps: the contact values hold 0 contacts, the tally 1"));
}

TEST(SummaryReportTest, OrdinaryMcNemarPPrintsAsBefore) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "paired.yaml", &study)));
  McSummary summary(study);
  AddDiscordant(10, &summary);  // two-sided 2 * 2^-10
  EXPECT_THAT(SummaryText(summary), HasSubstr("McNemar exact p = 0.001953 (two-sided)"));
  const nlohmann::json pair = SummaryJson(summary, SummaryProvenance{})["paired"][0];
  EXPECT_NEAR(pair["mcnemar_log10_p_two_sided"].get<double>(), std::log10(2.0 / 1024.0), 1e-14);
}

// Every sample invalid (a dispersion below the load-time rule can still draw only invalid plants in a
// small run): there is no rate, and it is written as null and printed as "no valid sample", never as
// a rate of 0 (issue 25 item 8).
TEST(SummaryReportTest, ARateOverNoValidSampleIsNullAndSaysSo) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "paired.yaml", &study)));
  McSummary summary(study);
  std::vector<RunResult> block(2 * 3);
  for (RunResult& r : block) r.outcome.kind = OutcomeKind::kInvalidSample;
  summary.Add(block);
  const RepeatableScan scan = [](const StreamChunkVisitor&) { return Status::Ok(); };
  ASSERT_TRUE(IsOk(summary.SetContactEnvelopes(scan)));
  const nlohmann::json doc = SummaryJson(summary, SummaryProvenance{});
  EXPECT_EQ(doc["variants"][0]["valid_samples"], 0);
  EXPECT_TRUE(doc["variants"][0]["success_rate"].is_null()) << doc["variants"][0]["success_rate"];
  EXPECT_TRUE(doc["variants"][1]["success_rate"].is_null());
  const std::string text = SummaryText(summary);
  EXPECT_THAT(text, HasSubstr("A (gtc): success 0/0 valid = no valid sample (3 invalid)"));
  EXPECT_THAT(text, Not(HasSubstr("valid = 0.0000")));
}

// The printed summary opens with its verdict and the note that the gains are the study's, with where
// the tuned comparison is (issue 26 item 2).
TEST(SummaryReportTest, OpensWithTheVerdictAndTheGainsNote) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(kTwoControllers, "paired.yaml", &study)));
  McSummary summary(study);
  AddDiscordant(10, &summary);  // A 10/10, B 0/10: McNemar two-sided p = 0.001953 < 0.05
  const std::string text = SummaryText(summary);
  EXPECT_EQ(text.find("most robust here: A, 1.0000 [0.7225, 1.0000] (Wilson 95 %); every pair differs (McNemar "
                      "exact, two-sided p < 0.05)\n"),
            0u)
      << text;
  EXPECT_THAT(text, HasSubstr("\n" + std::string(kGainsNote) + "\n"));
  EXPECT_THAT(kGainsNote, HasSubstr("the gains the study names"));
  EXPECT_THAT(kGainsNote, HasSubstr("configs/paper_mc_tuned.yaml, docs/tuning.md"));
}

TEST(SummaryReportTest, TheVerdictNamesThePairsItCannotTellApart) {
  // A 3 of 4, B 2 of 4, C 0 of 4: only A vs C has enough discordant samples, and not even it passes.
  std::vector<RankedVariant> variants = {{"A", 3, 4}, {"B", 2, 4}, {"C", 0, 4}};
  std::vector<PairedVerdict> pairs = {{"A", "B", 1.0, 0.0}, {"A", "C", 0.25, std::log10(0.25)},
                                      {"B", "C", 0.5, std::log10(0.5)}};
  EXPECT_EQ(VerdictText(variants, pairs),
            "most robust here: A, 0.7500 [0.3006, 0.9544] (Wilson 95 %); 0 of 3 pairs differ (McNemar exact, "
            "two-sided p < 0.05 / 3 pairs, Bonferroni); not told apart: A vs B (p = 1), A vs C (p = 0.25), B vs C "
            "(p = 0.5)");
  pairs.push_back({"A", "D", 1.0, 0.0});
  variants.push_back({"D", 0, 0});
  EXPECT_THAT(VerdictText(variants, pairs), HasSubstr("0 of 4 pairs differ (McNemar exact, two-sided p < 0.05 / 4 "
                                                      "pairs, Bonferroni); not told apart: A vs B (p = 1), A vs C (p "
                                                      "= 0.25), B vs C (p = 0.5) and 1 more"));
  EXPECT_EQ(VerdictText({{"A", 3, 4}}, {}), "one controller: A, 0.7500 [0.3006, 0.9544] (Wilson 95 %)");
  EXPECT_EQ(VerdictText({{"A", 0, 0}, {"B", 0, 0}}, {}), "no valid sample: no controller to rank");
}

}  // namespace
}  // namespace perch
