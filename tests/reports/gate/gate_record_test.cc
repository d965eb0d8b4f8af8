// The gate's record of a study (reports/gate/gate_record.h) on a small copy of configs/gate.yaml: the
// counts agree with the per-sample outcomes, every contact quantity is recorded at the baseline's
// quantiles and at the ones the study's gate asks for, the quantiles are those of the contact
// values the runs give, a stop before the first block leaves the record marked interrupted, and a
// study without samples is bad input.
#include "reports/gate/gate_record.h"
#include "reports/gate/baseline.h"
#include "reports/gate/gate.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/contact_quantities.h"
#include "engine/core/statistics.h"
#include "engine/run.h"
#include "engine/sampling/perturbation_design.h"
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

std::string ShippedGateStudy() {
  std::ifstream in(PERCH_SOURCE_DIR "/configs/gate.yaml", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 100 samples, and a q90 tolerance on U beside the shipped ones.
Study SmallGateStudy() {
  std::string text = Replaced(ShippedGateStudy(), "samples: 2000", "samples: 100");
  text = Replaced(text, "u_mps: {q05: 0.05, q50: 0.03, q95: 0.05}", "u_mps: {q05: 0.05, q50: 0.03, q90: 0.04, q95: 0.05}");
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(text, "gate_small.yaml", &study)));
  return study;
}

TEST(GateRecordTest, CountsAndEnvelopeAreThoseOfTheRuns) {
  const Study study = SmallGateStudy();
  GateRecord record;
  bool interrupted = true;
  const Status status = RecordGateStudy(study, {{.threads = 2}}, "test", &record, &interrupted);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_FALSE(interrupted);
  ASSERT_EQ(record.variants.size(), study.controllers.size());
  EXPECT_EQ(record.identity.samples, 100);

  // The same samples run one by one.
  const PerturbationDesign design(study.monte_carlo, 100, study.monte_carlo.seed);
  Simulator simulator(study.simulation.solver);
  for (std::size_t k = 0; k < record.variants.size(); ++k) {
    const VariantRecord& v = record.variants[k];
    std::vector<std::uint8_t> success;
    std::array<std::vector<double>, kContactQuantityCount> values;
    for (std::uint64_t i = 0; i < 100; ++i) {
      const RunResult r = RunOne(study, k, design.Draw(i), i, &simulator);
      success.push_back(r.verdict.success ? 1 : 0);
      if (!r.verdict.contact) continue;
      const ContactValues q = ContactQuantities(r.outcome);
      for (std::size_t c = 0; c < kContactQuantityCount; ++c) values[c].push_back(q[c]);
    }
    EXPECT_EQ(v.samples, 100);
    EXPECT_EQ(v.success, success);
    EXPECT_EQ(v.successes, std::count(success.begin(), success.end(), std::uint8_t{1}));
    EXPECT_EQ(v.contacts, static_cast<std::int64_t>(values[0].size()));
    ASSERT_GT(v.contacts, 0);
    ASSERT_EQ(v.envelope.size(), kContactQuantityCount);
    for (std::size_t c = 0; c < kContactQuantityCount; ++c) {
      const std::string name = ToString(ContactQuantity(c));
      ASSERT_TRUE(v.envelope.count(name)) << name;
      const std::map<std::string, double>& quantiles = v.envelope.at(name);
      std::vector<std::string> keys;
      for (const auto& [key, value] : quantiles) keys.push_back(key);
      EXPECT_EQ(keys, (std::vector<std::string>{"q01", "q05", "q50", "q90", "q95", "q99"})) << name;
      std::sort(values[c].begin(), values[c].end());
      EXPECT_EQ(quantiles.at("q90"), EstimateQuantile(values[c], 0.90).value) << name;
      EXPECT_EQ(quantiles.at("q50"), EstimateQuantile(values[c], 0.50).value) << name;
    }
  }
}

TEST(GateRecordTest, StopBeforeTheFirstBlockIsInterrupted) {
  const Study study = SmallGateStudy();
  const std::atomic<bool> stop{true};
  GateRecord record;
  bool interrupted = false;
  EXPECT_TRUE(RecordGateStudy(study, {{.threads = 1, .stop = &stop}}, "test", &record, &interrupted).ok());
  EXPECT_TRUE(interrupted);
}

TEST(GateRecordTest, StudyWithoutSamplesIsBadInput) {
  std::string text = ShippedGateStudy();
  text = text.substr(0, text.find("monte_carlo:"));
  Study study;
  ASSERT_TRUE(IsOk(LoadStudyFromText(text, "no_samples.yaml", &study)));
  GateRecord record;
  const Status status = GateRecordSkeleton(study, "test", &record);
  EXPECT_EQ(status.code, StatusCode::kBadInput);
  EXPECT_FALSE(status.message.empty());
}

// Invalid samples (a mass dispersion that reaches below -0.235 kg) are counted apart from solver
// failures, the success rate is over the valid samples, and the gate compares their count on its own.
TEST(GateRecordTest, InvalidSamplesAreCountedApartAndTheGateComparesThemSeparately) {
  std::string text = Replaced(ShippedGateStudy(), "samples: 2000", "samples: 100");
  text = Replaced(text, "    z0_m: !Uniform {min: -0.03, max: 0.03}\n",
                  "    z0_m: !Uniform {min: -0.03, max: 0.03}\n    mass_kg: !Gaussian {mean: 0, stddev: 0.2}\n");
  Study study;
  std::string error;
  ASSERT_TRUE(IsOk(LoadStudyFromText(text, "gate_heavy.yaml", &study)));
  GateRecord record;
  bool interrupted = true;
  ASSERT_TRUE(RecordGateStudy(study, {{.threads = 2}}, "test", &record, &interrupted).ok());
  const VariantRecord& v = record.variants[0];
  ASSERT_TRUE(v.outcomes.count("invalid_sample")) << "no invalid sample in 100 draws";
  const std::int64_t invalid = v.outcomes.at("invalid_sample");
  EXPECT_GT(invalid, 0);
  EXPECT_EQ(v.solver_failures, 0);  // an invalid plant is not a solver failure
  // The record survives the baseline file.
  GateRecord parsed;
  ASSERT_EQ(Keep(ParseBaseline(BaselineToJson(record, true), "b.json", &parsed), &error), StatusCode::kOk) << error;
  GateReport report;
  CompareWithBaseline(study.gate, parsed, record, &report);
  EXPECT_TRUE(report.passed()) << report.ToText();
  bool found = false;
  for (const GateCheck& c : report.checks) {
    if (c.variant == v.name && c.check == "invalid samples") {
      found = true;
      EXPECT_EQ(c.baseline_text, std::to_string(invalid));
      EXPECT_EQ(c.current_text, std::to_string(invalid));
      EXPECT_FALSE(c.regressed);
    }
    if (c.variant == v.name && c.check == "success rate") {
      EXPECT_THAT(c.current_text, HasSubstr("/" + std::to_string(100 - invalid) + ")"));
    }
    if (c.variant == v.name && c.check == "solver failures") EXPECT_EQ(c.current_text, "0");
  }
  EXPECT_TRUE(found) << report.ToText();
  // A change in the invalid count (what perch accepts as a plant) fails the gate, apart from solver failures.
  GateRecord edited = record;
  for (VariantRecord& r : edited.variants) {
    r.outcomes["invalid_sample"] -= 1;
    r.outcomes["cannot_hover"] += 1;
  }
  GateRecord changed;
  ASSERT_EQ(Keep(ParseBaseline(BaselineToJson(edited, true), "b.json", &changed), &error), StatusCode::kOk) << error;
  GateReport second;
  CompareWithBaseline(study.gate, changed, record, &second);
  EXPECT_FALSE(second.passed());
  EXPECT_THAT(second.ToText(), HasSubstr("REGRESSED: " + v.name + " invalid samples: " + std::to_string(invalid - 1) +
                                         " -> " + std::to_string(invalid)));
}

}  // namespace
}  // namespace perch
