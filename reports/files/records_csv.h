// Per-sample records of a Monte Carlo batch as CSV text: one row per sample and controller variant,
// with the perturbation values, the outcome, the contact state, each criterion's signed margin and
// the solver's work; an invalid_sample (never simulated) has empty time and state columns. The
// header is the first line; units, types and the schema version are in the Table Schema sidecar
// records.schema.json (reports/forms/table_schema.h, RecordsSchema). Rows are written with shortest
// round-trip numbers, so parsing a row gives back every value the summary uses bit for bit: that
// is how a resumed run, a merge of shards and MPI rank 0 rebuild the statistics from records.
// When a controller of the study has memory, optional columns "controller_<state>" end each row:
// its states at the end of the run (Outcome::controller_state), empty for a controller without them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/perturbation.h"
#include "engine/core/status.h"
#include "engine/run.h"
#include "engine/study/study.h"
#include "reports/forms/run_result_fields.h"
#include "reports/forms/table_schema.h"

namespace perch {

// 2: the header on the first line (1 had a "#" comment line above it).
inline constexpr int kRecordsSchemaVersion = 2;

// What the text of a records file depends on besides the results: the variant names (in study
// order), the perturbation columns and the controllers' state columns.
struct RecordsLayout {
  std::vector<std::string> controller_names;
  std::vector<PerturbationTarget> columns;
  // The state columns at the end of the header ("controller_<name>"): the union of the study's
  // controllers' States() in study order (first appearance; two controllers with a state of the same
  // name share its column). None when no controller has memory, so such a study's files stay as before.
  std::vector<std::string> state_names;
  // Per variant (parallel to controller_names, or empty when state_names is): the index in
  // state_names of each of its states, in Outcome::controller_state's order.
  std::vector<std::vector<std::size_t>> variant_states;
};
RecordsLayout MakeRecordsLayout(const Study& study, std::vector<PerturbationTarget> columns);
// The layout of the rows of the study's variants `variants` only (in that order; the header stays
// the whole study's): perch replay --records.
RecordsLayout SelectVariants(const RecordsLayout& layout, const std::vector<std::size_t>& variants);

// The columns of records.csv with their types, units and descriptions: the header and the sidecar.
TableSchema RecordsSchema(const RecordsLayout& layout);
// The CSV header line (without newline), for tests and readers.
std::string RecordsCsvHeader(const RecordsLayout& layout);
// The header line ending in a newline: the first bytes of records.csv.
std::string RecordsCsvPreamble(const RecordsLayout& layout);

// The rows of one block (as handed over by the batch runner), appended to *out. A row fills the
// state columns of its variant when its controller_state holds all of them (any run of a law with
// memory but an invalid_sample, which was never simulated) and leaves every other one empty.
void FormatRecordRows(const RecordsLayout& layout, std::uint64_t first_index,
                      std::span<const Perturbation> perturbations, std::span<const RunResult> results,
                      std::string* out);

// Appends the rows of `rows` (whole lines written by FormatRecordRows) whose success is 0 to *out:
// what --records failures keeps (an invalid_sample is not a success, so it is kept too).
void FailingRecordRows(const RecordsLayout& layout, std::string_view rows, std::string* out);

// Parses rows written by FormatRecordRows back into the fields the summary uses (outcome kind,
// time, contact state, steps, rhs evaluations, message, controller state; verdict success, contact
// and margins).
// The rows must be whole lines for samples first_index, first_index + 1, ... with every variant in
// layout order. On success appends one RunResult per row to *results and sets *samples; with
// `perturbations`, also appends each sample's perturbation (the layout's columns; zero elsewhere).
// Bad input naming the line (counted from the first row given) otherwise.
Status ParseRecordRows(const RecordsLayout& layout, std::string_view text, std::uint64_t first_index,
                       std::vector<RunResult>* results, std::uint64_t* samples,
                       std::vector<Perturbation>* perturbations = nullptr);

// True for a row written before invalid_sample existed that would read differently today: a
// solver_failure for a dispersed plant or wind that was not valid (a resume redoes such chunks so
// that the run ends as a fresh one would).
bool IsPreInvalidSampleRecord(const RunResult& result);

// The perturbation columns of a header line written by RecordsCsvHeader (without newline) and, with
// `state_names`, its state columns' names (without "controller_"); bad input when the line is not
// such a header.
Status ParseRecordsHeader(std::string_view line, std::vector<PerturbationTarget>* columns,
                          std::vector<std::string>* state_names = nullptr);

// The sample index at the start of a record row; false when the row does not start with one.
bool ParseRecordSample(std::string_view row, std::uint64_t* sample);

}  // namespace perch
