// The output folder of `perch mc`: records.csv streamed in checksummed chunks
// (reports/files/records_checkpoint.h) with the contact quantities beside it in contacts.bin
// (reports/files/contact_spill.h), the resolved study, and at the end summary.json and failures.csv (or
// shard.json for `--shard K/N`) and run_info.json. RunFolder is the McRecordSink of engine/monte_carlo.h: it turns
// blocks into record rows, and on --resume replays the intact chunks into the summary. The folder's
// rules (lock, manifest, --force, --resume) are reports/files/output_folder.h's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/monte_carlo.h"
#include "reports/files/contact_spill.h"
#include "reports/files/output_folder.h"
#include "reports/files/records_checkpoint.h"
#include "reports/files/records_csv.h"

namespace perch {

struct RunFolderOptions {
  std::string dir;
  bool resume = false;  // continue the run in dir from its last intact chunk (or start it)
  bool force = false;   // a non-empty dir: replace perch's result files in it
  std::vector<std::string> inputs;  // what the run reads (the study file): never its output
  std::vector<std::string> writes;  // top-level names written after the run (the report): checked up front
  // What the records keep (--records): csv and csv.zst every row (resumable), failures the failing
  // rows only, none nothing; the summary is computed from the results either way.
  RecordsFormat records = RecordsFormat::kCsv;
};

// The identity line of a run's records.chunks: a resume must present the same. It holds the hash of
// the resolved study, the sample range and options, and one word KEY=HASH per input file the study
// read (Study::input_files: a cases_file's content, which the resolved study only names), and
// "records=FORMAT" unless the records are plain csv.
std::string RunIdentity(const std::string& config_hash, const std::vector<InputFile>& inputs, const McRange& range,
                        const McOptions& options, RecordsFormat records = RecordsFormat::kCsv);

// The first difference between two resolved studies, as "KEY: A (before) vs B (now)"; empty when equal.
std::string DescribeStudyDifference(const std::string& before_yaml, const std::string& now_yaml);

// The end of a run, a resume or a merge: the contact envelopes of *summary from `output`'s
// contacts.bin and, with write_failures, failures.csv from it (one row per run that did not succeed).
Status FinishSummary(OutputFolder* output, const Study& study, bool write_failures, McSummary* summary);

// The peak resident memory of this process so far (getrusage's ru_maxrss), in bytes.
std::uint64_t MaxResidentBytes();

class RunFolder : public McRecordSink {
 public:
  RunFolder(const Study& study, const std::vector<PerturbationTarget>& columns);

  // Opens `output` on options.dir (the lock, reports/files/output_folder.h), then resumes the run there
  // (replaying its intact chunks into *summary) or starts a fresh one. A changed study, a folder
  // that is not empty (without force) or holds nothing to resume is bad input. `output` outlives
  // this object's use: the report is written through it after the run.
  Status Open(const RunFolderOptions& options, const std::string& identity, std::uint64_t first, McSummary* summary,
              OutputFolder* output);
  std::uint64_t start() const { return start_; }  // the first sample still to run
  bool resumed() const { return resumed_; }
  std::uint64_t dropped_bytes() const { return dropped_bytes_; }  // a torn chunk cut off on resume
  // The resume met rows of an older perch that recorded invalid plants as solver failures
  // (IsPreInvalidSampleRecord): they and everything after them are redone.
  bool redid_older_records() const { return redid_older_records_; }

  void Encode(std::uint64_t first, std::span<const Perturbation> perturbations, std::span<const RunResult> results,
              std::string* bytes) override;
  bool Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results, std::uint64_t* samples,
              std::string* error) override;
  bool Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes, std::span<const RunResult> results,
             std::string* error) override;

  bool Close(std::string* error) { return records_.Close(error) && contacts_.Close(error); }
  // Writes `name` (summary.json or shard.json) and run_info.json.
  Status WriteResults(const std::string& name, const nlohmann::json& results, const nlohmann::json& run_info);

 private:
  Status Resume(const std::string& identity, std::uint64_t first, McSummary* summary);
  Status Start(const std::string& identity, std::uint64_t first);

  const Study& study_;
  std::vector<PerturbationTarget> columns_;
  RecordsLayout layout_;
  RecordsCheckpoint records_;
  ContactSpill contacts_;
  std::string contact_bytes_;
  RecordsFormat format_ = RecordsFormat::kCsv;
  std::string failing_rows_;  // --records failures: the failing rows of the block being stored
  std::string dir_;
  OutputFolder* output_ = nullptr;
  std::uint64_t start_ = 0;
  std::uint64_t dropped_bytes_ = 0;
  bool resumed_ = false;
  bool redid_older_records_ = false;
};

}  // namespace perch
