// The `tune:` section (engine/study/tune_spec.h): the surrogate's closed form, the margin scales, and the
// section as the study reader reads, records and refuses it.
#include "engine/study/tune_spec.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

using ::testing::HasSubstr;

Verdict ContactWithMargins(double smallest_pitch_margin_rad) {
  Verdict v;
  v.contact = true;
  v.margins.fill(1.0);  // far inside every other criterion
  v.margins[static_cast<std::size_t>(Criterion::kPitch)] = smallest_pitch_margin_rad;
  return v;
}

TEST(TuneSpecTest, TheSurrogateIsTheLogisticOfTheSmallestNormalisedMarginOverTheTemperature) {
  const SuccessCriteria criteria;  // pitch tolerance 0.1 rad
  TuneSpec tune;
  tune.temperature = 0.25;
  const auto scales = MarginScales(criteria, MarginScale::kEnvelope);
  // Pitch margin 0.05 rad of a 0.1 rad tolerance: normalised 0.5, the smallest; 1 / (1 + e^-2).
  EXPECT_DOUBLE_EQ(SurrogateTerm(ContactWithMargins(0.05), scales, tune), 1.0 / (1.0 + std::exp(-2.0)));
  EXPECT_DOUBLE_EQ(SurrogateTerm(ContactWithMargins(-0.05), scales, tune), 1.0 / (1.0 + std::exp(2.0)));
  // Unscaled: the pitch margin itself.
  const auto unit = MarginScales(criteria, MarginScale::kNone);
  EXPECT_DOUBLE_EQ(SurrogateTerm(ContactWithMargins(0.05), unit, tune), 1.0 / (1.0 + std::exp(-0.2)));
  // No contact: no_contact_margin.
  Verdict none;
  none.margins.fill(std::numeric_limits<double>::quiet_NaN());
  tune.no_contact_margin = -0.5;
  EXPECT_DOUBLE_EQ(SurrogateTerm(none, scales, tune), 1.0 / (1.0 + std::exp(2.0)));
}

TEST(TuneSpecTest, EnvelopeScalesAreTheHalfWidthsOfTheEnvelope) {
  SuccessCriteria c;
  const auto s = MarginScales(c, MarginScale::kEnvelope);
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(Criterion::kMinNormalSpeed)], 0.45);  // (1.2 - 0.3) / 2
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(Criterion::kMaxNormalSpeed)], 0.45);
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(Criterion::kHeight)], c.height_tolerance_m);
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(Criterion::kContactTime)], c.max_contact_time_s);
}

TEST(TuneSpecTest, TheSectionIsReadInOrderAndRecordedInTheResolvedStudy) {
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText("tune:\n  parameters: {pitch_gain_Nmprad: {min: 0.1, max: 2, scale: linear},\n"
                                     "               position_gain_Npm: {}}\n  max_evaluations: 40\n  seed: 5\n",
                                     "t.yaml", &study)));
  ASSERT_EQ(study.tune.parameters.size(), 2u);
  EXPECT_EQ(study.tune.parameters[0].key, "pitch_gain_Nmprad");
  EXPECT_EQ(study.tune.parameters[0].scale, TuneScale::kLinear);
  EXPECT_EQ(study.tune.parameters[1].key, "position_gain_Npm");
  EXPECT_EQ(study.tune.max_evaluations, 40);
  EXPECT_THAT(study.resolved_yaml, HasSubstr("tune:\n  parameters:\n    pitch_gain_Nmprad:\n      min: 0.1\n"));
  EXPECT_THAT(study.resolved_yaml, HasSubstr("  max_evaluations: 40\n"));
  EXPECT_THAT(study.resolved_yaml, HasSubstr("  algorithm: direct_l+bobyqa\n"));
  // Without a tune section the resolved study has none (the shipped studies' outputs are unchanged).
  ASSERT_TRUE(IsOk(LoadStudyFromText("name: plain\n", "p.yaml", &study)));
  EXPECT_THAT(study.resolved_yaml, ::testing::Not(HasSubstr("tune:")));
}

TEST(TuneSpecTest, RefusesBadSections) {
  const struct {
    const char* yaml;
    const char* message;
  } cases[] = {
      {"tune: {seed: 4, validation_seed: 4}\n", "tune.validation_seed = 4. Violated constraint: validation_seed != seed"},
      {"tune: {relative_min: 2, relative_max: 1}\n", "relative_max = 1. Violated constraint: relative_max > relative_min"},
      {"tune: {parameters: {position_gain_Npm: {min: 5, max: 2}}}\n", "max = 2. Violated constraint: max > min"},
      {"tune: {parameters: {position_gain_Npm: {mni: 5}}}\n", "mni"},
      {"tune: {parameters: [position_gain_Npm]}\n", "Expected a map"},
      {"tune: {algorithm: nelder}\n", "algorithm = nelder. Violated constraint: one of crs2+bobyqa, direct_l+bobyqa"},
      {"tune: {temprature: 1}\n", "temprature"},
  };
  for (const auto& c : cases) {
    Study study;
    std::string error;
    EXPECT_TRUE(IsBadInput(LoadStudyFromText(c.yaml, "bad.yaml", &study), &error)) << c.yaml;
    EXPECT_THAT(error, HasSubstr(c.message)) << c.yaml;
    EXPECT_THAT(error, HasSubstr("bad.yaml:")) << c.yaml;
  }
}

}  // namespace
}  // namespace perch
