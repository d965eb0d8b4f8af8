// Per-sample records of a Monte Carlo batch, streamed to a CSV file in sample-index order: one row
// per sample and controller variant, with the perturbation values, the outcome, the contact state,
// each criterion's signed margin and the solver's work. The header names units and the schema.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "engine/perturbation.h"
#include "engine/run.h"
#include "engine/study.h"

namespace perch {

inline constexpr int kRecordsSchemaVersion = 1;

class RecordsCsvWriter {
 public:
  RecordsCsvWriter() = default;
  ~RecordsCsvWriter();
  RecordsCsvWriter(const RecordsCsvWriter&) = delete;
  RecordsCsvWriter& operator=(const RecordsCsvWriter&) = delete;

  // `columns` are the perturbation targets written per row. False with *error on I/O failure.
  bool Open(const std::string& path, const Study& study, std::vector<PerturbationTarget> columns, std::string* error);
  // Appends one block (as handed over by the batch runner) and flushes it.
  bool Append(std::uint64_t first_index, std::span<const Perturbation> perturbations,
              std::span<const RunResult> results, std::string* error);
  bool Close(std::string* error);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<std::string> controller_names_;
  std::vector<PerturbationTarget> columns_;
  std::string buffer_;
};

// The CSV header line (without newline), for tests and readers.
std::string RecordsCsvHeader(const std::vector<PerturbationTarget>& columns);

}  // namespace perch
