// The cases file a study names (`cases_file:`): case rows from CSV, a header
// `name,<target>,<target>...` (targets as in engine/core/perturbation.h), then one case per line;
// lines starting with # are comments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// What loading a study keeps per row of its cases file (issue 25 item 4): the Case, its line in the
// resolved study and its name's entry in the duplicate check, with the parsing's copies; measured
// about 1.6 KB a row (README, "Cases"). With the file's bytes, the estimate a cases file is checked
// against before its rows are parsed.
inline constexpr std::uint64_t kCasesFileBytesPerRow = 2048;

// Bad input (naming the file, its rows and the estimate) when `rows` rows and `file_bytes` bytes do
// not fit `budget_bytes` (0: the machine's available memory: engine/core/memory_budget.h).
Status CheckCasesFileMemory(const std::string& shown_path, std::uint64_t rows, std::uint64_t file_bytes,
                            std::uint64_t budget_bytes);

// Reads the file at `path` (`shown_path` is how messages name it: as the study wrote it). Fills
// *cases and *content_hash (the bytes' ConfigHash, which a resume compares: reports/files/run_folder.h,
// RunIdentity). A file that cannot be read or does not follow the format is kBadInput (the study
// named it), an I/O error while reading kFailure; the message names the file and line. A file whose
// lines would not fit `memory_budget_bytes` (CheckCasesFileMemory) is bad input before any is parsed.
Status ReadCasesFile(const std::string& path, const std::string& shown_path, std::vector<Case>* cases,
                     std::string* content_hash, std::uint64_t memory_budget_bytes = 0);

}  // namespace perch
