// The output folder of `perch mc` and the library entry point that runs a study into it
// (RunMonteCarloIntoFolder): records.csv streamed in checksummed chunks
// (reports/files/records_checkpoint.h) with the contact quantities beside it in contacts.bin
// (reports/files/contact_spill.h), the resolved study, and at the end summary.json and failures.csv (or
// shard.json for `--shard K/N`) and run_info.json (reports/files/run_info.h). RunFolder is the McRecordSink of
// engine/monte_carlo.h: it turns blocks into record rows, and on --resume replays the intact chunks into
// the summary. The folder's rules (lock, manifest, --force, --resume) are reports/files/output_folder.h's.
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
#include "reports/files/run_info.h"
#include "reports/forms/summary_report.h"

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

// The first difference between two resolved studies, as "KEY: A (before) vs B (now)" (or the names
// given instead of before and now); empty when equal.
std::string DescribeStudyDifference(const std::string& before_yaml, const std::string& now_yaml,
                                    const std::string& before_name = "before", const std::string& now_name = "now");

// The end of a run, a resume or a merge: the contact envelopes of *summary from `output`'s
// contacts.bin and, with write_failures, failures.csv from it (one row per run that did not succeed).
Status FinishSummary(OutputFolder* output, const Study& study, bool write_failures, McSummary* summary);

// summary.json's provenance of a Monte Carlo run of `study` over `range` (perch mc and the Python
// module's run_mc alike).
SummaryProvenance McProvenance(const Study& study, const McRange& range, bool complete,
                               const std::string& engine_version);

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
  Status Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results,
                std::uint64_t* samples) override;
  Status Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
               std::span<const RunResult> results) override;

  Status Close() {
    if (Status s = records_.Close(); !s.ok()) return s;
    return contacts_.Close();
  }
  // Writes `name` (summary.json or shard.json) and run_info.json.
  Status WriteResults(const std::string& name, const nlohmann::json& results, const RunInfo& run_info);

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

// ---- A study's Monte Carlo run into a run folder: perch mc as a library ----
// In the manner of Ceres' Solve(options, problem, &summary): the caller loads the study and applies
// its overrides (engine/study_overrides.h), sets the options, and decides what to print and which
// exit code the Status means; this prints nothing.

struct McFolderOptions {
  McOptions run;                   // the range and the run control (threads, block size, stop, progress)
  RunFolderOptions folder;
  OutputFolder* output = nullptr;  // opened on rank 0 and kept (locked) for the report; null: one of its own
  std::string engine_version;      // summary.json's provenance
};

struct McFolderSummary {
  bool writer = true;        // this process wrote the files (rank 0)
  bool ran = false;          // the folder was opened and the run started: a failure after it is the run's
  McRange range;
  std::uint64_t resumed_from = 0;  // first sample this invocation ran (range.first unless resumed)
  std::uint64_t samples_done = 0;  // one past the last sample written (absolute index)
  bool resumed = false;
  std::uint64_t dropped_bytes = 0;   // a torn chunk cut off on resume
  bool redid_older_records = false;  // RunFolder::redid_older_records
  bool interrupted = false;
  bool stopped_by_halfwidth = false;  // --until-halfwidth reached its target
  RunInfo info;              // what run_info.json says
  std::string summary_text;  // SummaryText of the statistics (reports/forms/summary_report.h)
};

// Runs `study` into options.folder.dir: on rank 0 the folder opened (fresh, --force or --resume),
// every block stored, then summary.json and failures.csv (a shard: shard.json) and run_info.json.
// Ok when whole; kStopped when options.run.control.stop ended it (every file written, marked
// incomplete); kTargetNotReached when --until-halfwidth stopped at its cap (every file written);
// otherwise why nothing usable was written. Ranks other than 0 return the code only.
Status RunMonteCarloIntoFolder(const Study& study, const McFolderOptions& options, McFolderSummary* summary);

}  // namespace perch
