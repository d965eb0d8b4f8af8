#include "reports/files/records_csv.h"

#include <algorithm>
#include <charconv>
#include <limits>

#include "engine/core/format.h"
#include "reports/forms/controller_state_fields.h"

namespace perch {
namespace {

// The fields of a row before the margins: sample, controller, the perturbation columns, outcome,
// success, time and the six contact-state values (time and state empty for an invalid_sample).
constexpr std::size_t kStateColumns = 6;
constexpr std::size_t kStateIndices[kStateColumns] = {kX, kZ, kPitch, kU, kW, kQ};

bool ParseDouble(std::string_view text, double* value) {
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), *value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

template <typename Int>
bool ParseInt(std::string_view text, Int* value) {
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), *value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// The state columns of one row: the variant's own (`slots`) from controller_state when it holds all
// of them, every other cell empty.
void AppendStateCells(std::size_t count, const std::vector<std::size_t>& slots, const RunResult& r,
                      std::string* buffer) {
  const bool filled = !slots.empty() && r.outcome.controller_state.size() == slots.size();
  for (std::size_t column = 0; column < count; ++column) {
    *buffer += ',';
    const auto own = std::find(slots.begin(), slots.end(), column);
    if (filled && own != slots.end()) *buffer += FormatDouble(r.outcome.controller_state[own - slots.begin()]);
  }
}

// The state columns of one row back into controller_state: the variant's own all numbers or all
// empty (then none), every other cell empty.
bool ParseStateCells(std::span<const std::string_view> cells, const std::vector<std::size_t>& slots,
                     std::vector<double>* state) {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (!cells[c].empty() && std::find(slots.begin(), slots.end(), c) == slots.end()) return false;
  }
  if (slots.empty() || cells[slots[0]].empty()) {
    for (std::size_t s : slots) {
      if (!cells[s].empty()) return false;
    }
    return true;
  }
  state->resize(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!ParseDouble(cells[slots[i]], &(*state)[i])) return false;
  }
  return true;
}

}  // namespace

RecordsLayout MakeRecordsLayout(const Study& study, std::vector<PerturbationTarget> columns) {
  RecordsLayout layout;
  for (const ControllerSpec& c : study.controllers) layout.controller_names.push_back(c.name);
  layout.columns = std::move(columns);
  std::vector<std::vector<std::size_t>> variant_states;
  for (const ControllerSpec& c : study.controllers) {
    std::vector<std::size_t>& slots = variant_states.emplace_back();
    for (const std::string& name : StateNames(c.controller->States())) {
      const auto found = std::find(layout.state_names.begin(), layout.state_names.end(), name);
      slots.push_back(static_cast<std::size_t>(found - layout.state_names.begin()));
      if (found == layout.state_names.end()) layout.state_names.push_back(name);
    }
  }
  // A study without memory has no state columns and keeps the rows it always had.
  if (!layout.state_names.empty()) layout.variant_states = std::move(variant_states);
  return layout;
}

RecordsLayout SelectVariants(const RecordsLayout& layout, const std::vector<std::size_t>& variants) {
  RecordsLayout selected = layout;
  selected.controller_names.clear();
  selected.variant_states.clear();
  for (std::size_t k : variants) {
    selected.controller_names.push_back(layout.controller_names.at(k));
    if (!layout.variant_states.empty()) selected.variant_states.push_back(layout.variant_states.at(k));
  }
  return selected;
}

TableSchema RecordsSchema(const RecordsLayout& layout) {
  const std::vector<PerturbationTarget>& columns = layout.columns;
  TableSchema schema;
  schema.name = "perch records";
  schema.version = kRecordsSchemaVersion;
  schema.description =
      "One row per sample and controller variant, in sample order. The state is the contact state (or the "
      "state where the run ended); empty time and state columns mark an invalid_sample (never simulated); "
      "empty margins mark a run without contact.";
  schema.primary_key = {"sample", "controller"};
  schema.fields.push_back({"sample", "integer", "sample index of the study's design (the --sample of perch replay)", "", {}});
  schema.fields.push_back({"controller", "string", "controller variant name (the study's controllers)", "", {}});
  for (PerturbationTarget t : columns) {
    schema.fields.push_back(NumberField("d_" + ToString(t), "perturbation of " + ToString(t) + " (additive)"));
  }
  for (TableField& f : RunResultFields()) schema.fields.push_back(std::move(f));
  for (TableField& f : ControllerStateFields(layout.state_names,
                                             "state of the controller's memory at the end of the run; empty for a "
                                             "controller without it")) {
    schema.fields.push_back(std::move(f));
  }
  return schema;
}

std::string RecordsCsvHeader(const RecordsLayout& layout) { return CsvHeader(RecordsSchema(layout)); }

std::string RecordsCsvPreamble(const RecordsLayout& layout) { return RecordsCsvHeader(layout) + "\n"; }

void FormatRecordRows(const RecordsLayout& layout, std::uint64_t first_index,
                      std::span<const Perturbation> perturbations, std::span<const RunResult> results,
                      std::string* out) {
  std::string& buffer = *out;
  const std::size_t variants = layout.controller_names.size();
  for (std::size_t j = 0; j < perturbations.size(); ++j) {
    for (std::size_t k = 0; k < variants; ++k) {
      const RunResult& r = results[j * variants + k];
      buffer += std::to_string(first_index + j);
      buffer += ',';
      buffer += layout.controller_names[k];
      for (PerturbationTarget t : layout.columns) {
        buffer += ',';
        buffer += FormatDouble(perturbations[j][static_cast<std::size_t>(t)]);
      }
      buffer += ',';
      buffer += ToString(r.outcome.kind);
      buffer += r.verdict.success ? ",1" : ",0";
      // An invalid sample was never simulated: no time, no state (zeros would read as a real state).
      const bool simulated = r.outcome.kind != OutcomeKind::kInvalidSample;
      buffer += ',';
      if (simulated) buffer += FormatDouble(r.outcome.time_s);
      for (std::size_t i : kStateIndices) {
        buffer += ',';
        if (simulated) buffer += FormatDouble(r.outcome.state[i]);
      }
      for (double m : r.verdict.margins) {
        buffer += ',';
        if (r.verdict.contact) buffer += FormatDouble(m);
      }
      buffer += ',';
      buffer += std::to_string(r.outcome.steps);
      buffer += ',';
      buffer += std::to_string(r.outcome.rhs_evaluations);
      buffer += ',';
      for (char ch : r.outcome.message) buffer += (ch == ',' || ch == '\n' || ch == '"') ? ';' : ch;
      if (!layout.state_names.empty()) AppendStateCells(layout.state_names.size(), layout.variant_states[k], r, &buffer);
      buffer += '\n';
    }
  }
}

void FailingRecordRows(const RecordsLayout& layout, std::string_view rows, std::string* out) {
  // success is the field after sample, controller, the perturbation columns and outcome.
  const std::size_t success_field = 2 + layout.columns.size() + 1;
  std::size_t pos = 0;
  while (pos < rows.size()) {
    const std::size_t end = std::min(rows.find('\n', pos), rows.size() - 1) + 1;
    const std::string_view line = rows.substr(pos, end - pos);
    std::size_t field_start = 0;
    for (std::size_t f = 0; f < success_field && field_start != std::string_view::npos; ++f) {
      field_start = line.find(',', field_start);
      if (field_start != std::string_view::npos) ++field_start;
    }
    if (field_start != std::string_view::npos && line.substr(field_start, 2) == "0,") out->append(line);
    pos = end;
  }
}

Status ParseRecordRows(const RecordsLayout& layout, std::string_view text, std::uint64_t first_index,
                       std::vector<RunResult>* results, std::uint64_t* samples,
                       std::vector<Perturbation>* perturbations) {
  const std::size_t variants = layout.controller_names.size();
  const std::size_t fixed_fields = 2 + layout.columns.size() + 3 + kStateColumns + kCriterionCount + 2;
  const std::size_t all_fields = fixed_fields + 1 + layout.state_names.size();
  std::vector<std::string_view> fields;
  std::size_t row = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t newline = text.find('\n', pos);
    const auto fail = [&](const std::string& what) {
      return Status::BadInput("record row " + std::to_string(row + 1) + ": " + what);
    };
    if (newline == std::string_view::npos) return fail("no newline at the end of the row (torn write)");
    const std::string_view line = text.substr(pos, newline - pos);
    pos = newline + 1;
    // The message never contains a comma: split the fixed fields off the front, then the message
    // and the state columns after it.
    fields.clear();
    std::size_t start = 0;
    while (fields.size() + 1 < all_fields) {
      const std::size_t comma = line.find(',', start);
      if (comma == std::string_view::npos) return fail("expected " + std::to_string(all_fields) + " fields");
      fields.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    fields.push_back(line.substr(start));
    // Without state columns the message is the rest of the line, as it always was.
    if (!layout.state_names.empty() && fields.back().find(',') != std::string_view::npos) {
      return fail("expected " + std::to_string(all_fields) + " fields");
    }
    const std::string_view message = fields[fixed_fields];
    const std::uint64_t expected_sample = first_index + row / variants;
    const std::size_t variant = row % variants;
    std::uint64_t sample = 0;
    if (!ParseInt(fields[0], &sample) || sample != expected_sample) {
      return fail("sample = " + std::string(fields[0]) + ", expected " + std::to_string(expected_sample));
    }
    if (fields[1] != layout.controller_names[variant]) {
      return fail("controller = " + std::string(fields[1]) + ", expected " + layout.controller_names[variant]);
    }
    if (perturbations != nullptr && variant == 0) {
      Perturbation p{};
      for (std::size_t c = 0; c < layout.columns.size(); ++c) {
        if (!ParseDouble(fields[2 + c], &p[static_cast<std::size_t>(layout.columns[c])])) {
          return fail("a perturbation value is not a number");
        }
      }
      perturbations->push_back(p);
    }
    std::size_t f = 2 + layout.columns.size();
    RunResult r;
    if (!FromString(std::string(fields[f]), &r.outcome.kind)) return fail("unknown outcome " + std::string(fields[f]));
    ++f;
    if (fields[f] != "0" && fields[f] != "1") return fail("success = " + std::string(fields[f]) + ", expected 0 or 1");
    r.verdict.success = fields[f] == "1";
    ++f;
    if (r.outcome.kind == OutcomeKind::kInvalidSample) {
      for (std::size_t i = 0; i <= kStateColumns; ++i) {
        if (!fields[f++].empty()) return fail("an invalid_sample must have empty time_s and state columns");
      }
    } else {
      if (!ParseDouble(fields[f++], &r.outcome.time_s)) return fail("time_s is not a number");
      for (std::size_t i : kStateIndices) {
        if (!ParseDouble(fields[f++], &r.outcome.state[i])) return fail("a state value is not a number");
      }
    }
    r.verdict.contact = !fields[f].empty();
    for (double& m : r.verdict.margins) {
      if (r.verdict.contact ? !ParseDouble(fields[f], &m) : !fields[f].empty()) {
        return fail("margins must be all numbers (contact) or all empty");
      }
      if (!r.verdict.contact) m = std::numeric_limits<double>::quiet_NaN();
      ++f;
    }
    if (!ParseInt(fields[f++], &r.outcome.steps) || !ParseInt(fields[f++], &r.outcome.rhs_evaluations)) {
      return fail("steps or rhs_evaluations is not an integer");
    }
    r.outcome.message = std::string(message);
    if (!layout.state_names.empty() &&
        !ParseStateCells(std::span(fields).subspan(fixed_fields + 1), layout.variant_states[variant],
                         &r.outcome.controller_state)) {
      return fail("the controller_* columns must hold this controller's states (all numbers or all empty) and "
                  "nothing for another controller's");
    }
    results->push_back(std::move(r));
    ++row;
  }
  if (row % variants != 0) {
    return Status::BadInput("record rows end inside sample " + std::to_string(first_index + row / variants));
  }
  *samples = row / variants;
  return Status::Ok();
}

bool IsPreInvalidSampleRecord(const RunResult& result) {
  return result.outcome.kind == OutcomeKind::kSolverFailure &&
         (result.outcome.message.starts_with("dispersed plant is invalid: ") ||
          result.outcome.message.starts_with("sampled wind is invalid: "));
}

Status ParseRecordsHeader(std::string_view line, std::vector<PerturbationTarget>* columns,
                          std::vector<std::string>* state_names) {
  columns->clear();
  constexpr std::string_view kStart = "sample,controller";
  std::size_t pos = kStart.size();
  if (line.substr(0, pos) != kStart) {
    return Status::BadInput("not a records header: it does not start with " + std::string(kStart));
  }
  // The perturbation columns ",d_<target>" stand between the controller and the outcome.
  while (line.substr(pos, 3) == ",d_") {
    const std::size_t end = std::min(line.find(',', pos + 1), line.size());
    PerturbationTarget target;
    if (!FromString(std::string(line.substr(pos + 3, end - pos - 3)), &target)) {
      return Status::BadInput("unknown perturbation column " + std::string(line.substr(pos + 1, end - pos - 1)));
    }
    columns->push_back(target);
    pos = end;
  }
  RecordsLayout layout;
  layout.columns = *columns;
  const std::string fixed = RecordsCsvHeader(layout);
  // The state columns ",controller_<name>" end the header (a study with memory).
  const std::string_view prefix = ",controller_";
  pos = fixed.size();
  while (line.starts_with(fixed) && line.substr(pos, prefix.size()) == prefix) {
    const std::size_t end = std::min(line.find(',', pos + 1), line.size());
    layout.state_names.emplace_back(line.substr(pos + prefix.size(), end - pos - prefix.size()));
    pos = end;
  }
  if (line != RecordsCsvHeader(layout)) {
    return Status::BadInput("not a records header of schema " + std::to_string(kRecordsSchemaVersion));
  }
  if (state_names != nullptr) *state_names = std::move(layout.state_names);
  return Status::Ok();
}

bool ParseRecordSample(std::string_view row, std::uint64_t* sample) {
  return ParseInt(row.substr(0, row.find(',')), sample);
}

}  // namespace perch
