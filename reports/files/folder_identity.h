// identity.json: what a run folder's results came from, written beside study.resolved.yaml by every
// command that writes one (mc, a shard, merge, cases, sweep, rare --out, tune, ablate), and checked
// before a folder is read back to rerun something (perch replay, perch merge of its shards). It holds
//  - "files": the content hash (engine/core/hash.h, ConfigHash) of each file that defines what a
//    replay reruns: study.resolved.yaml, and rare.json for perch rare;
//  - "study_fields": the hash of every scalar of the resolved study by key path, so that a changed file
//    is refused with the fields that differ (monte_carlo.seed, controllers[0].gains.k_x), not a hash;
//  - "inputs": the files the study read besides itself (Study::input_files: a cases_file), with their
//    hashes, as provenance: the resolved study holds their content inline, so a replay never reads them.
// perch writes no symlinks into a run folder, so one where a read file should be is refused as well.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study.h"
#include "reports/files/output_folder.h"

namespace perch {

inline constexpr const char* kIdentityFileName = "identity.json";
inline constexpr const char* kResolvedStudyFileName = "study.resolved.yaml";
inline constexpr int kIdentitySchemaVersion = 1;

// A file of the folder whose bytes define the run, as written.
struct DefiningFile {
  std::string name;  // relative to the folder, no '/'
  std::string content;
};

// identity.json's text for a folder holding `study`'s resolved form (always a defining file), the
// further `defining` files and `inputs` (the study's input_files as first loaded).
std::string FolderIdentityJson(const Study& study, const std::vector<InputFile>& inputs,
                               std::span<const DefiningFile> defining = {});

// study.resolved.yaml, then identity.json with `inputs` (by default the study's own input_files).
Status WriteStudyAndIdentity(OutputFolder& folder, const Study& study);
Status WriteStudyAndIdentity(OutputFolder& folder, const Study& study, const std::vector<InputFile>& inputs);
// identity.json alone, once every defining file is written (perch rare: after rare.json).
Status WriteFolderIdentity(OutputFolder& folder, const Study& study, const std::vector<InputFile>& inputs,
                           std::span<const DefiningFile> defining);

// The input files identity.json in `dir` records; empty when it has none (an older perch's folder).
// Bad input when the file is there but not a perch identity.json.
Status ReadIdentityInputs(const std::string& dir, std::vector<InputFile>* inputs);

// A study loaded from a run folder's study.resolved.yaml against what its identity.json records: bad
// input naming the first of the study's input files (its plugins, whose code the resolved study
// names by path only) whose content hash differs from the run's, or that the run did not record.
// A folder without identity.json passes (CheckFolderIdentity notes it).
Status CheckInputsAsRecorded(const std::string& dir, const std::vector<InputFile>& loaded);
// The same between two recorded lists (perch merge's shards): the first input of `theirs` whose
// hash differs from `ours`' same key, as "KEY PATH: content hash A (DIR) vs B (DIR)"; empty when none.
std::string InputsDifference(const std::vector<InputFile>& ours, const std::string& our_dir,
                             const std::vector<InputFile>& theirs, const std::string& their_dir);

// Before a run folder is read back: bad input when study.resolved.yaml or identity.json is a
// symlink, or a defining file differs from its recorded hash (the message names the fields of the
// study that differ). A folder without identity.json (written by a perch before it existed) passes
// with *note saying that it could not be checked; otherwise *note is empty.
Status CheckFolderIdentity(const std::string& dir, std::string* note);

}  // namespace perch
