// records.csv and the trace CSV of a study whose controllers have memory (controllers/controller.h):
// the optional "controller_<state>" columns, their union over the study's controllers, their round
// trip bit for bit through ParseRecordRows (what resume, merge and MPI rank 0 rebuild from), and
// the empty cells of a controller without memory and of an invalid_sample.
#include "reports/files/records_csv.h"

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/format.h"
#include "engine/run.h"
#include "engine/simulator.h"
#include "engine/study/study_reader.h"
#include "reports/files/trace_csv.h"
#include "reports/forms/controller_state_fields.h"
#include "tests/status_testing.h"

namespace perch {
namespace {

// GTC without memory, GTC with a disturbance observer (continuous states) and Mod with one on a
// noisy 500 Hz flight computer (the same state names, as discrete states).
const char* kStatefulStudy = R"(
name: records_state_test
simulation:
  solver: {max_steps: 100000}
controllers:
  - {name: GTC, type: gtc}
  - {name: GTC-DOB, type: gtc, disturbance_observer_radps: 10}
  - name: Mod-DOB-500Hz
    type: mod
    disturbance_observer_radps: 10
    flight_computer:
      rate_hz: 500
      noise: {x_m: 0.002, z_m: 0.002, pitch_rad: 0.01, u_mps: 0.02, w_mps: 0.02, q_radps: 0.05}
monte_carlo:
  samples: 12
  seed: 7
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
    drag_coefficient_Nspm: 0.047
    wind_u_mps: !Uniform {min: -0.5, max: 0.5}
)";

Study LoadOrDie(const std::string& yaml) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(yaml, "test.yaml", &study)));
  return study;
}

std::vector<std::uint64_t> Bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> bits;
  for (double v : values) bits.push_back(std::bit_cast<std::uint64_t>(v));
  return bits;
}

const std::vector<PerturbationTarget> kColumns = {PerturbationTarget::kU0, PerturbationTarget::kDrag,
                                                  PerturbationTarget::kWindU};

// In wind (through the drag) so that the observers have a force to estimate.
Perturbation InWind(double u0_mps, double wind_u_mps) {
  Perturbation p{};
  p[static_cast<std::size_t>(PerturbationTarget::kU0)] = u0_mps;
  p[static_cast<std::size_t>(PerturbationTarget::kDrag)] = 0.047;
  p[static_cast<std::size_t>(PerturbationTarget::kWindU)] = wind_u_mps;
  return p;
}

TEST(RecordsStateColumnsTest, LayoutIsTheUnionOfTheControllersStatesInStudyOrder) {
  const Study study = LoadOrDie(kStatefulStudy);
  const RecordsLayout layout = MakeRecordsLayout(study, kColumns);
  EXPECT_EQ(layout.state_names, (std::vector<std::string>{"observer_x_N", "observer_z_N"}));
  ASSERT_EQ(layout.variant_states.size(), 3u);
  EXPECT_TRUE(layout.variant_states[0].empty());
  EXPECT_EQ(layout.variant_states[1], (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(layout.variant_states[2], (std::vector<std::size_t>{0, 1}));
  const std::string header = RecordsCsvHeader(layout);
  EXPECT_TRUE(header.ends_with(",message,controller_observer_x_N,controller_observer_z_N")) << header;
  const TableSchema schema = RecordsSchema(layout);
  ASSERT_GE(schema.fields.size(), 2u);
  const TableField& last = schema.fields.back();
  EXPECT_EQ(last.name, "controller_observer_z_N");
  EXPECT_EQ(last.unit, "N");
  EXPECT_EQ(last.type, "number");
  EXPECT_EQ(last.description, "state of the controller's memory at the end of the run; empty for a controller without it");
  // The header gives back the perturbation and the state columns.
  std::vector<PerturbationTarget> columns;
  std::vector<std::string> state_names;
  const Status parsed = ParseRecordsHeader(header, &columns, &state_names);
  ASSERT_TRUE(parsed.ok()) << parsed.message;
  EXPECT_EQ(columns, kColumns);
  EXPECT_EQ(state_names, layout.state_names);
  EXPECT_EQ(ParseRecordsHeader(header + ",extra", &columns, &state_names).code, StatusCode::kBadInput);
  // Replay's rows of one variant keep that variant's slots.
  const RecordsLayout selected = SelectVariants(layout, {2});
  EXPECT_EQ(selected.controller_names, (std::vector<std::string>{"Mod-DOB-500Hz"}));
  EXPECT_EQ(selected.variant_states, (std::vector<std::vector<std::size_t>>{{0, 1}}));
  EXPECT_EQ(selected.state_names, layout.state_names);
}

TEST(RecordsStateColumnsTest, AStudyWithoutMemoryHasNoStateColumn) {
  std::string yaml = kStatefulStudy;
  yaml.replace(yaml.find("disturbance_observer_radps: 10"), 30, "disturbance_observer_radps: 0");
  yaml.replace(yaml.find("disturbance_observer_radps: 10"), 30, "disturbance_observer_radps: 0");
  const RecordsLayout layout = MakeRecordsLayout(LoadOrDie(yaml), kColumns);
  EXPECT_TRUE(layout.state_names.empty());
  EXPECT_TRUE(layout.variant_states.empty());
  EXPECT_TRUE(RecordsCsvHeader(layout).ends_with(",rhs_evaluations,message"));
}

TEST(RecordsStateColumnsTest, RowsGiveBackTheControllerStateBitForBit) {
  const Study study = LoadOrDie(kStatefulStudy);
  const RecordsLayout layout = MakeRecordsLayout(study, kColumns);
  Simulator simulator(study.simulation.solver);
  std::vector<Perturbation> perturbations;
  std::vector<RunResult> results;
  for (std::uint64_t i = 0; i < 6; ++i) {
    Perturbation p = InWind(-0.3 + 0.1 * static_cast<double>(i), 0.4 - 0.15 * static_cast<double>(i));
    if (i == 4) p[static_cast<std::size_t>(PerturbationTarget::kMass)] = -1.0;  // an invalid_sample
    perturbations.push_back(p);
    for (std::size_t k = 0; k < study.controllers.size(); ++k) {
      results.push_back(RunOne(study, k, p, 20 + i, &simulator));
    }
  }
  ASSERT_EQ(results[4 * 3 + 1].outcome.kind, OutcomeKind::kInvalidSample);
  std::string rows;
  FormatRecordRows(layout, 20, perturbations, results, &rows);
  std::vector<RunResult> parsed;
  std::uint64_t samples = 0;
  const Status status = ParseRecordRows(layout, rows, 20, &parsed, &samples);
  ASSERT_TRUE(status.ok()) << status.message;
  ASSERT_EQ(samples, 6u);
  ASSERT_EQ(parsed.size(), results.size());
  std::size_t with_state = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const bool stateful = i % 3 != 0 && results[i].outcome.kind != OutcomeKind::kInvalidSample;
    EXPECT_EQ(results[i].outcome.controller_state.size(), stateful ? 2u : 0u) << "row " << i;
    EXPECT_EQ(Bits(parsed[i].outcome.controller_state), Bits(results[i].outcome.controller_state)) << "row " << i;
    EXPECT_EQ(parsed[i].outcome.message, results[i].outcome.message);
    with_state += stateful ? 1 : 0;
  }
  EXPECT_EQ(with_state, 10u);
  // A controller without memory, and an invalid_sample, leave the state cells empty.
  std::vector<std::string> lines;
  for (std::size_t pos = 0; pos < rows.size();) {
    const std::size_t end = rows.find('\n', pos);
    lines.push_back(rows.substr(pos, end - pos));
    pos = end + 1;
  }
  ASSERT_EQ(lines.size(), results.size());
  EXPECT_TRUE(lines[0].ends_with(",,")) << lines[0];
  EXPECT_TRUE(lines[4 * 3 + 1].ends_with(",,")) << lines[4 * 3 + 1];
  EXPECT_FALSE(lines[1].ends_with(",")) << lines[1];
  // A value in the state column of a controller without memory is refused, naming the row.
  const std::string bad = lines[0].substr(0, lines[0].size() - 2) + ",1,\n";
  std::vector<RunResult> ignored;
  const Status refused = ParseRecordRows(SelectVariants(layout, {0}), bad, 20, &ignored, &samples);
  EXPECT_EQ(refused.code, StatusCode::kBadInput);
  EXPECT_NE(refused.message.find("record row 1: the controller_* columns"), std::string::npos) << refused.message;
  // A row with a field past the state columns, or without them, is refused.
  EXPECT_EQ(ParseRecordRows(SelectVariants(layout, {1}), lines[1] + ",9\n", 20, &ignored, &samples).code,
            StatusCode::kBadInput);
  EXPECT_EQ(ParseRecordRows(SelectVariants(layout, {1}), lines[1].substr(0, lines[1].rfind(',')) + "\n", 20, &ignored,
                            &samples).code,
            StatusCode::kBadInput);
  // The failing rows keep their state cells.
  std::string failing;
  FailingRecordRows(layout, rows, &failing);
  EXPECT_NE(failing.find(lines[4 * 3 + 1] + "\n"), std::string::npos);
}

TEST(TraceStateColumnsTest, TraceCarriesTheStatesOverTime) {
  const Study study = LoadOrDie(kStatefulStudy);
  for (std::size_t k : {std::size_t{1}, std::size_t{2}}) {
    Simulator simulator(study.simulation.solver);
    std::vector<TraceRow> trace;
    RunOne(study, k, InWind(0.0, 0.5), 0, &simulator, &trace);
    ASSERT_GT(trace.size(), 2u);
    const std::vector<std::string> states = StateNames(study.controllers[k].controller->States());
    const std::string csv = TraceCsv(trace, states);
    const std::string header = csv.substr(0, csv.find('\n'));
    EXPECT_EQ(header, CsvHeader(TraceSchema(states)));
    EXPECT_TRUE(header.ends_with(",rotor4_command_radps,controller_observer_x_N,controller_observer_z_N")) << header;
    EXPECT_EQ(TraceSchema(states).fields.back().unit, "N");
    // The last row's last two cells are the run's final states, shortest round trip.
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    const TraceRow& row = trace.back();
    ASSERT_EQ(row.controller_state.size(), 2u);
    EXPECT_TRUE(last.ends_with("," + FormatDouble(row.controller_state[0]) + "," + FormatDouble(row.controller_state[1]) + "\n"))
        << last;
  }
  // A law without memory: the trace of before.
  EXPECT_EQ(CsvHeader(TraceSchema({})).find("controller_"), std::string::npos);
}

}  // namespace
}  // namespace perch
