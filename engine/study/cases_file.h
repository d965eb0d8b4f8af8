// The cases file a study names (`cases_file:`): case rows from CSV, a header
// `name,<target>,<target>...` (targets as in engine/core/perturbation.h), then one case per line;
// lines starting with # are comments.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"

namespace perch {

// Reads the file at `path` (`shown_path` is how messages name it: as the study wrote it). Fills
// *cases and *content_hash (the bytes' ConfigHash, which a resume compares: reports/files/run_folder.h,
// RunIdentity). A file that cannot be read or does not follow the format is kBadInput (the study
// named it), an I/O error while reading kFailure; the message names the file and line.
Status ReadCasesFile(const std::string& path, const std::string& shown_path, std::vector<Case>* cases,
                     std::string* content_hash);

}  // namespace perch
