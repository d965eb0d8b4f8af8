// The baseline file: packing of per-sample outcomes, the JSON round trip, corruption and format
// errors, and the sample-set identity (what it covers and what it leaves to the gate).
#include "reports/gate/baseline.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/hash.h"
#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

// A Status's message kept in *message (for the assertions' output and the message checks below) and its kind.
StatusCode Keep(const Status& status, std::string* message) {
  *message = status.message;
  return status.code;
}

using ::testing::HasSubstr;
using ::testing::Not;

TEST(PackOutcomesTest, FourSamplesPerHexDigitFirstSampleInTheHighBit) {
  EXPECT_EQ(PackOutcomes({1, 0, 0, 0, 1, 1, 1, 1, 0, 1}), std::vector<std::string>{"8f4"});
  EXPECT_TRUE(PackOutcomes({}).empty());
  std::vector<std::uint8_t> many(300, 1);
  const std::vector<std::string> lines = PackOutcomes(many);
  ASSERT_EQ(lines.size(), 2u);  // 75 digits: 64 + 11
  EXPECT_EQ(lines[0], std::string(64, 'f'));
  EXPECT_EQ(lines[1], std::string(11, 'f'));
}

TEST(PackOutcomesTest, UnpackInvertsPackAndRejectsBadText) {
  std::vector<std::uint8_t> outcomes;
  for (int i = 0; i < 1001; ++i) outcomes.push_back((i * 7919 % 13) < 4 ? 1 : 0);
  std::vector<std::uint8_t> back;
  ASSERT_TRUE(UnpackOutcomes(PackOutcomes(outcomes), 1001, &back));
  EXPECT_EQ(back, outcomes);
  EXPECT_FALSE(UnpackOutcomes({"8f4"}, 9, &back));   // 9 samples need 3 digits, but padding bit set
  EXPECT_FALSE(UnpackOutcomes({"8f4"}, 13, &back));  // 13 samples need 4 digits
  EXPECT_FALSE(UnpackOutcomes({"8g4"}, 10, &back));  // not hex
  EXPECT_FALSE(UnpackOutcomes({"8F4"}, 10, &back));  // upper case is not what perch writes
  EXPECT_TRUE(UnpackOutcomes({"8f4"}, 10, &back));
}

GateRecord SyntheticRecord() {
  GateRecord r;
  r.study = "synthetic";
  r.engine_version = "test";
  r.identity.study_hash = "0123456789abcdef";
  r.identity.section_hashes = {{"vehicle", "aaaa"}, {"monte_carlo", "bbbb"}};
  r.identity.samples_hash = "fedcba9876543210";
  r.identity.seed = 42;
  r.identity.samples = 6;
  r.identity.sampler = "pseudo_random";
  VariantRecord v;
  v.name = "GTC";
  v.type = "gtc";
  v.options_hash = "1111";
  v.samples = 6;
  v.success = {1, 0, 1, 1, 0, 0};
  v.successes = 3;
  v.contacts = 5;
  v.solver_failures = 1;
  v.outcomes = {{"contact", 5}, {"solver_failure", 1}};
  v.envelope["u_mps"] = {{"q05", 0.25}, {"q95", 1.0 / 3.0}};
  r.variants.push_back(v);
  return r;
}

TEST(BaselineJsonTest, RoundTripKeepsEveryValueExactly) {
  const GateRecord r = SyntheticRecord();
  GateRecord back;
  std::string error;
  ASSERT_EQ(Keep(ParseBaseline(BaselineToJson(r, true), "b.json", &back), &error), StatusCode::kOk) << error;
  EXPECT_EQ(back.study, r.study);
  EXPECT_EQ(back.engine_version, r.engine_version);
  EXPECT_EQ(back.identity.study_hash, r.identity.study_hash);
  EXPECT_EQ(back.identity.section_hashes, r.identity.section_hashes);
  EXPECT_EQ(back.identity.samples_hash, r.identity.samples_hash);
  EXPECT_EQ(back.identity.seed, 42u);
  EXPECT_EQ(back.identity.samples, 6);
  ASSERT_EQ(back.variants.size(), 1u);
  const VariantRecord& v = back.variants[0];
  EXPECT_EQ(v.success, r.variants[0].success);
  EXPECT_EQ(v.outcomes, r.variants[0].outcomes);
  EXPECT_EQ(v.envelope.at("u_mps").at("q95"), 1.0 / 3.0);  // bit for bit
  EXPECT_EQ(v.solver_failures, 1);
}

TEST(BaselineJsonTest, CountsOnlyDropsThePerSampleOutcomes) {
  GateRecord back;
  std::string error;
  const std::string text = BaselineToJson(SyntheticRecord(), false);
  EXPECT_EQ(text.find("success_bits"), std::string::npos);
  ASSERT_EQ(Keep(ParseBaseline(text, "b.json", &back), &error), StatusCode::kOk) << error;
  EXPECT_FALSE(back.variants[0].has_per_sample_outcomes());
  EXPECT_EQ(back.variants[0].successes, 3);
}

TEST(BaselineJsonTest, ChecksumIgnoresLayoutButCatchesAnyChangedValue) {
  const std::string text = BaselineToJson(SyntheticRecord(), true);
  GateRecord back;
  std::string error;
  ASSERT_EQ(Keep(ParseBaseline(nlohmann::json::parse(text).dump(7), "b.json", &back), &error), StatusCode::kOk) << error;
  std::string edited = text;
  edited.replace(edited.find("\"successes\": 3"), 14, "\"successes\": 4");
  EXPECT_EQ(Keep(ParseBaseline(edited, "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("b.json: checksum mismatch"));
  EXPECT_THAT(error, HasSubstr("corrupted or was edited by hand"));
  // Neither checksum is printed: the computed one would let anyone make the edit pass.
  EXPECT_THAT(error, Not(HasSubstr("fnv1a64:")));
}

// A baseline whose checksum was recomputed after an edit is still read strictly: a string where a
// number belongs names the field (bad input), never an exception; a seed >= 2^63 is a valid seed.
TEST(BaselineJsonTest, AValueOfTheWrongTypeNamesItsFieldEvenWithAValidChecksum) {
  const auto with_checksum = [](nlohmann::json doc) {
    doc.erase("checksum");
    doc["checksum"] = "fnv1a64:" + ConfigHash(doc.dump());
    return doc.dump(2);
  };
  nlohmann::json doc = nlohmann::json::parse(BaselineToJson(SyntheticRecord(), true));
  GateRecord back;
  std::string error;
  doc["sample_set"]["seed"] = std::uint64_t{1} << 63;
  ASSERT_EQ(Keep(ParseBaseline(with_checksum(doc), "b.json", &back), &error), StatusCode::kOk) << error;
  EXPECT_EQ(back.identity.seed, std::uint64_t{1} << 63);
  doc["sample_set"]["seed"] = "seven";
  EXPECT_EQ(Keep(ParseBaseline(with_checksum(doc), "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("b.json: field sample_set.seed = \"seven\". Expected an integer"));
  doc["sample_set"]["seed"] = 3;
  doc["variants"][0]["envelope"]["u_mps"]["q05"] = "fast";
  EXPECT_EQ(Keep(ParseBaseline(with_checksum(doc), "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("field variants[0].envelope.u_mps.q05 = \"fast\". Expected a number"));
}

TEST(BaselineJsonTest, RejectsNonJsonOtherFormatsAndInconsistentRecords) {
  GateRecord back;
  std::string error;
  EXPECT_EQ(Keep(ParseBaseline("{\"format\": \"perch-gate-baseline\", ", "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("b.json: not a valid baseline: not JSON"));
  EXPECT_EQ(Keep(ParseBaseline("{\"format\": \"something\"}", "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("not a perch gate baseline"));
  EXPECT_EQ(Keep(ParseBaseline("{\"format\": \"perch-gate-baseline\", \"format_version\": 99}", "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("format_version = 99. This perch reads version 1"));
  GateRecord inconsistent = SyntheticRecord();
  inconsistent.variants[0].successes = 2;  // the bits hold 3
  EXPECT_EQ(Keep(ParseBaseline(BaselineToJson(inconsistent, true), "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("success_bits holds 3 successes but successes = 2"));
}

TEST(BaselineFileTest, MissingFileSaysHowToCreateOne) {
  GateRecord back;
  std::string error;
  EXPECT_EQ(Keep(ReadBaselineFile("/nonexistent/b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("/nonexistent/b.json: cannot open the baseline for reading"));
  EXPECT_THAT(error, HasSubstr("--update-baseline"));
}

const char* kStudy = R"(
name: NAME
success: {max_normal_speed_mps: MAXU}
controllers: [{name: GTC, type: gtc, position_gain_Npm: KP}]
monte_carlo:
  samples: 50
  seed: 3
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
GATE
)";

SampleSetIdentity Identify(const std::string& name = "a", const std::string& kp = "5.875",
                           const std::string& max_u = "1.2", const std::string& gate = "",
                           const std::string& mc_from = "", const std::string& mc_to = "") {
  std::string text = kStudy;
  auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("NAME", name);
  replace("MAXU", max_u);
  replace("KP", kp);
  replace("GATE", gate);
  if (!mc_from.empty()) replace(mc_from, mc_to);
  Study study;
  std::string error;
  EXPECT_TRUE(IsOk(LoadStudyFromText(text, "s.yaml", &study)));
  SampleSetIdentity id;
  EXPECT_EQ(Keep(IdentifySampleSet(study, &id), &error), StatusCode::kOk) << error;
  return id;
}

TEST(SampleSetIdentityTest, LeavesOutNameControllersAndGate) {
  const SampleSetIdentity a = Identify();
  const SampleSetIdentity b = Identify("renamed", "1.0", "1.2", "gate: {significance: 0.05}");
  EXPECT_EQ(a.study_hash, b.study_hash);
  EXPECT_EQ(a.samples_hash, b.samples_hash);
  EXPECT_EQ(a.section_hashes, b.section_hashes);
  EXPECT_EQ(a.samples, 50);
  EXPECT_EQ(a.seed, 3u);
  EXPECT_EQ(a.sampler, "pseudo_random");
}

// The sections only other commands read: perch tune's output (tuned.yaml keeps its tune: section) and a
// sweep study are judged against a baseline of the same samples (issue 26 item 4).
TEST(SampleSetIdentityTest, LeavesOutTheSectionsOnlyOtherCommandsRead) {
  const SampleSetIdentity a = Identify();
  for (const std::string section :
       {"tune: {parameters: {}, training_samples: 10}",
        "sweep: {axes: [{target: u0_mps, min: -0.1, max: 0.1, points: 5}], inner_samples: 0}",
        "ablation: {controller: GTC, factorial: true}"}) {
    const SampleSetIdentity b = Identify("a", "5.875", "1.2", section);
    EXPECT_EQ(a.study_hash, b.study_hash) << section;
    EXPECT_EQ(a.section_hashes, b.section_hashes) << section;
    EXPECT_EQ(a.samples_hash, b.samples_hash) << section;
  }
}

std::string MismatchMessage(const SampleSetIdentity& baseline_id, const SampleSetIdentity& current) {
  GateRecord baseline;
  baseline.identity = baseline_id;
  baseline.engine_version = "test";
  std::string error;
  EXPECT_EQ(Keep(CheckSameSampleSet(baseline, current, "b.json", "s.yaml"), &error), StatusCode::kBadInput);
  return error;
}

TEST(SampleSetIdentityTest, SeedNPerturbationsAndEnvelopeAreEachAMismatchThatSaysWhat) {
  const SampleSetIdentity a = Identify();
  std::string error;
  GateRecord same;
  same.identity = a;
  EXPECT_EQ(Keep(CheckSameSampleSet(same, a, "b.json", "s.yaml"), &error), StatusCode::kOk) << error;

  std::string seed = MismatchMessage(a, Identify("a", "5.875", "1.2", "", "seed: 3", "seed: 4"));
  EXPECT_THAT(seed, HasSubstr("b.json: the baseline was made for a different sample set than s.yaml"));
  EXPECT_THAT(seed, HasSubstr("seed 3 in the baseline, 4 in the study"));
  EXPECT_THAT(seed, HasSubstr("sections that differ: monte_carlo"));
  EXPECT_THAT(seed, HasSubstr("perch gate s.yaml --update-baseline b.json"));
  EXPECT_THAT(MismatchMessage(a, Identify("a", "5.875", "1.2", "", "samples: 50", "samples: 49")),
              HasSubstr("N = 50 samples in the baseline, 49 in the study"));
  EXPECT_THAT(MismatchMessage(a, Identify("a", "5.875", "1.2", "", "max: 0.3", "max: 0.2")),
              HasSubstr("sections that differ: monte_carlo"));
  EXPECT_THAT(MismatchMessage(a, Identify("a", "5.875", "1.1")), HasSubstr("sections that differ: success"));
}

TEST(SampleSetIdentityTest, SameTextOtherSamplesIsStillAMismatch) {
  const SampleSetIdentity a = Identify();
  SampleSetIdentity drawn_differently = a;
  drawn_differently.samples_hash = "0000000000000000";
  EXPECT_THAT(MismatchMessage(a, drawn_differently), HasSubstr("the same study text draws other samples"));
}

// A number JSON can write but a double cannot hold (1e999) is bad input naming the file, not an
// "internal error" from the parser's overflow exception (issue 25 item 7).
TEST(BaselineJsonTest, ANumberThatOverflowsADoubleIsBadInput) {
  std::string text = BaselineToJson(SyntheticRecord(), true);
  text.replace(text.find("\"successes\": 3"), 14, "\"successes\": 1e999");
  GateRecord back;
  std::string error;
  EXPECT_EQ(Keep(ParseBaseline(text, "b.json", &back), &error), StatusCode::kBadInput);
  EXPECT_THAT(error, HasSubstr("b.json: not a valid baseline: not JSON"));
  EXPECT_THAT(error, HasSubstr("number overflow"));
}

}  // namespace
}  // namespace perch
