#include "engine/study/cases_file.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "engine/core/format.h"
#include "engine/core/hash.h"
#include "engine/core/memory_budget.h"
#include "engine/core/text_file.h"
#include "engine/study/study_names.h"

namespace perch {
namespace {

// One line split at its commas; a trailing comma ends in an empty field.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream row(line);
  std::string field;
  while (std::getline(row, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

// The header `name,<target>,...`: the targets of the columns after the name.
Status ReadHeader(const std::vector<std::string>& fields, const std::string& where,
                  std::vector<PerturbationTarget>* columns) {
  if (fields.empty() || fields[0] != "name") return Status::BadInput(where + "the first column must be `name`");
  for (std::size_t i = 1; i < fields.size(); ++i) {
    PerturbationTarget t;
    if (!FromString(fields[i], &t)) return Status::BadInput(where + "unknown perturbation column " + ShowName(fields[i]));
    if (std::find(columns->begin(), columns->end(), t) != columns->end()) {
      return Status::BadInput(where + "column " + fields[i] + " is given twice. Expected each target at most once");
    }
    columns->push_back(t);
  }
  return Status::Ok();
}

Status ReadRow(const std::vector<std::string>& fields, const std::string& where,
               const std::vector<PerturbationTarget>& columns, Case* c) {
  if (fields.size() != columns.size() + 1) {
    return Status::BadInput(where + "expected " + std::to_string(columns.size() + 1) + " fields, found " +
                            std::to_string(fields.size()));
  }
  c->name = fields[0];
  const std::string violation = NameViolation(c->name);
  if (!violation.empty()) {
    return Status::BadInput(where + "name = " + ShowName(c->name) + ". Violated constraint: " + violation);
  }
  c->perturbation.fill(0.0);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string& text = fields[i + 1];
    double value = 0.0;
    std::string why;  // the YAML values' parser (engine/core/format.h): 1e-400 underflows here too
    if (!ParseNumber(text, &value, &why)) {
      return Status::BadInput(where + ToString(columns[i]) + " = " + ShowName(text) + ". " +
                              (why == "Expected a number" ? "Expected a finite number" : why));
    }
    c->perturbation[static_cast<std::size_t>(columns[i])] = value;
  }
  return Status::Ok();
}

}  // namespace

Status CheckCasesFileMemory(const std::string& shown_path, std::uint64_t rows, std::uint64_t file_bytes,
                            std::uint64_t budget_bytes) {
  return CheckMemoryBudget(shown_path + ": the cases file's " + std::to_string(rows) + " lines",
                           file_bytes + rows * kCasesFileBytesPerRow, budget_bytes,
                           "its bytes + " + std::to_string(kCasesFileBytesPerRow) + " bytes per line");
}

Status ReadCasesFile(const std::string& path, const std::string& shown_path, std::vector<Case>* cases,
                     std::string* content_hash, std::uint64_t memory_budget_bytes) {
  std::string bytes;
  if (const FileRead read = ReadFile(path, kDataFileLimitBytes, &bytes); read != FileRead::kOk) {
    std::string message = read == FileRead::kCannotOpen ? shown_path + ": cannot open the cases file for reading"
                                                        : FileReadMessage(read, shown_path, kDataFileLimitBytes);
    return read == FileRead::kReadError ? Status::Failure(std::move(message)) : Status::BadInput(std::move(message));
  }
  const std::uint64_t lines = static_cast<std::uint64_t>(std::count(bytes.begin(), bytes.end(), '\n')) + 1;
  if (Status fits = CheckCasesFileMemory(shown_path, lines, bytes.size(), memory_budget_bytes); !fits.ok()) return fits;
  *content_hash = ConfigHash(bytes);
  std::istringstream in(std::move(bytes));
  std::vector<PerturbationTarget> columns;
  std::string line;
  int line_number = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);
    const std::string where = shown_path + ":" + std::to_string(line_number) + ": ";
    if (header) {
      if (Status status = ReadHeader(fields, where, &columns); !status.ok()) return status;
      header = false;
      continue;
    }
    Case c;
    if (Status status = ReadRow(fields, where, columns, &c); !status.ok()) return status;
    cases->push_back(c);
  }
  if (header) return Status::BadInput(shown_path + ": the cases file is empty. Expected a header `name,...`");
  return Status::Ok();
}

}  // namespace perch
