#include "reports/files/run_folder.h"

#include <algorithm>
#include <filesystem>
#include <memory>

#include "engine/core/config_reader.h"
#include "engine/core/hash.h"
#include "engine/core/format.h"
#include "engine/core/text_file.h"
#include "engine/mpi_ranks.h"
#include "reports/files/folder_identity.h"
#include "reports/files/shard_info.h"
#include "reports/forms/summary_report.h"

namespace perch {

std::string RunIdentity(const std::string& config_hash, const std::vector<InputFile>& inputs, const McRange& range,
                        const McOptions& options, RecordsFormat records) {
  const bool sharded = options.shard_count > 0;
  const std::uint64_t block = std::max<std::uint64_t>(1, options.control.block_size);
  std::string files;  // none for every shipped study: their identity lines stay as they were
  for (const InputFile& input : inputs) files += " " + input.key + "=" + input.hash;
  return "config=" + config_hash + files + " first=" + std::to_string(range.first) + " end=" + std::to_string(range.end) +
         " block=" + std::to_string(block) + " until_halfwidth=" + FormatDouble(options.until_halfwidth) +
         (options.until_halfwidth > 0.0 ? " max_samples=" + std::to_string(options.max_samples) : "") +
         (sharded ? " shard=" + std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count) : "") +
         (records != RecordsFormat::kCsv ? " records=" + ToString(records) : "");
}

std::string DescribeStudyDifference(const std::string& before_yaml, const std::string& now_yaml,
                                    const std::string& before_name, const std::string& now_name) {
  if (before_yaml == now_yaml) return "";
  const std::string d = DescribeYamlDifference(before_yaml, now_yaml, before_name, now_name);
  return d.empty() ? "the resolved studies differ in formatting only" : d;
}

RunFolder::RunFolder(const Study& study, const std::vector<PerturbationTarget>& columns)
    : study_(study), columns_(columns), layout_(MakeRecordsLayout(study, columns)) {}

Status RunFolder::Open(const RunFolderOptions& options, const std::string& identity, std::uint64_t first,
                       McSummary* summary, OutputFolder* output) {
  dir_ = options.dir;
  output_ = output;
  start_ = first;
  format_ = options.records;
  if (options.resume && !KeepsEveryRow(format_)) {
    return Status::BadInput("--resume with --records " + ToString(format_) +
                            ": the folder keeps no rows of the passing samples, so the statistics cannot be rebuilt "
                            "from it. Rerun without --resume (--force to replace the folder), or run with --records "
                            "csv.zst to keep every row compressed and resumable");
  }
  OutputFolderOptions folder;
  folder.dir = dir_;
  folder.command = "perch mc";
  folder.force = options.force;
  folder.resume = options.resume;
  folder.resumable = true;
  folder.inputs = options.inputs;
  folder.writes = options.writes;
  for (const char* name : {"records.csv", "records.csv.zst", "failing_records.csv", "records.schema.json",
                           "failing_records.schema.json", kChunksFileName, kContactsFileName, kFailuresFileName,
                           "failures.schema.json",
                           kResolvedStudyFileName, kIdentityFileName, "run_info.json"}) {
    folder.writes.push_back(name);
  }
  if (Status s = output->Open(folder); !s.ok()) return s;
  std::error_code ec;
  if (options.resume) {
    // What a resume reads must be a regular file: a FIFO would hang it, a symlink lead elsewhere.
    for (const std::string& name : {std::string(kChunksFileName), RecordsFileName(format_), std::string(kContactsFileName),
                                    std::string("study.resolved.yaml")}) {
      const auto status = std::filesystem::symlink_status(dir_ + "/" + name, ec);
      if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
        return Status::BadInput(dir_ + "/" + name + ": exists and is not a regular file, so the run there cannot "
                                                    "be resumed; use --force to start over");
      }
    }
  }
  if (options.resume && std::filesystem::exists(dir_ + "/" + kChunksFileName, ec)) {
    return Resume(identity, first, summary);
  }
  // A resume of a run killed before its first chunk simply starts it again.
  if (options.resume) {
    if (!output->HoldsOnlyPerchFiles()) {
      return Status::BadInput(dir_ + " is not empty but holds no records.chunks, so there is nothing to resume: "
                                     "pass --force to replace perch's files in it, or choose another --out");
    }
    if (Status s = output->RemovePerchFiles(); !s.ok()) return s;
  }
  return Start(identity, first);
}

// An input file whose content changed since the run started (its KEY=HASH word differs): named
// before anything else is compared, since the resolved study names the file but may not show the change.
namespace {
Status CheckInputFilesUnchanged(const std::string& dir, const std::vector<InputFile>& inputs) {
  if (inputs.empty()) return Status::Ok();
  std::string theirs;
  if (Status s = ReadRunIdentity(dir, &theirs); !s.ok()) return s.Prefixed("--resume refused");
  for (const InputFile& input : inputs) {
    const std::string then = IdentityValue(theirs, input.key);
    if (then == input.hash) continue;
    return Status::BadInput(
        "--resume refused: " + input.key + " " + input.path + " " +
        (then.empty() ? std::string("was not part of the run in ") + dir + " (or was not hashed by the perch that started it)"
                      : "has changed since the run in " + dir + " was started (content hash " + then + " then, " +
                            input.hash + " now)") +
        "; resuming would mix rows of two versions. Resume with the file as it was, or use --force to start over");
  }
  return Status::Ok();
}

// A merged folder, or options of the run's identity (reports/files/run_folder.h's RunIdentity) that
// differ, named as the options a user types: checked before the study, since --until-halfwidth and
// --max-samples also change the resolved study's monte_carlo.samples (the design's size).
Status CheckRunOptionsUnchanged(const std::string& dir, const std::string& now) {
  std::string then;
  if (!ReadRunIdentity(dir, &then).ok()) return Status::Ok();  // no run line: the records scan names it
  if (const std::string merged = IdentityValue(then, "merged"); !merged.empty()) {
    return Status::BadInput("--resume refused: " + dir + " is the merge of " + merged +
                            " shards (perch merge), not a run that can continue. Resume the shards (perch mc "
                            "--shard K/N --resume, each into its own folder) and merge them again, or rerun the "
                            "study into " + dir + " with --force");
  }
  struct Option {
    const char* key;
    const char* option;
    const char* absent;  // what a missing word means: csv for records, none for the rest
  };
  static constexpr Option kOptions[] = {{"records", "--records", "csv"},
                                        {"until_halfwidth", "--until-halfwidth", ""},
                                        {"max_samples", "--max-samples", ""},
                                        {"shard", "--shard", ""}};
  for (const Option& o : kOptions) {
    // until_halfwidth=0 is the word of a run without the option.
    auto shown = [&o](std::string value) {
      if (value.empty() || (value == "0" && std::string_view(o.key) == "until_halfwidth")) value = o.absent;
      return value.empty() ? std::string("no ") + o.option : std::string(o.option) + " " + value;
    };
    const std::string before = shown(IdentityValue(then, o.key));
    const std::string after = shown(IdentityValue(now, o.key));
    if (before == after) continue;
    return Status::BadInput("--resume refused: " + dir + " was started with " + before + ", this run has " + after +
                            ". A resume must repeat the run's options; use --force to start over");
  }
  return Status::Ok();
}

}  // namespace

Status RunFolder::Resume(const std::string& identity, std::uint64_t first, McSummary* summary) {
  if (Status s = CheckRecordsVersion(dir_); !s.ok()) return s.Prefixed("--resume refused");
  if (Status s = CheckRunOptionsUnchanged(dir_, identity); !s.ok()) return s;
  if (Status s = CheckInputFilesUnchanged(dir_, study_.input_files); !s.ok()) return s;
  std::string unchecked;  // an older perch's folder: the comparison below is all there is
  if (Status s = CheckFolderIdentity(dir_, &unchecked); !s.ok()) return s.Prefixed("--resume refused");
  std::string before;
  const std::string resolved = dir_ + "/study.resolved.yaml";
  if (const FileRead read = ReadFile(resolved, kStudyFileLimitBytes, &before); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, resolved, kStudyFileLimitBytes) +
                            ", so the run there cannot be checked; use --force to start over");
  }
  const std::string difference = DescribeStudyDifference(before, study_.resolved_yaml);
  if (!difference.empty()) {
    return Status::BadInput("--resume refused: the study differs from the one the run in " + dir_ +
                            " was started with: " + difference +
                            ". Resume with the same study and options, or use --force to start over");
  }
  // contacts.bin must hold every intact chunk's contact records: a chunk whose records it lacks
  // (a kill between the two files) or that differ is redone.
  const std::string contacts_path = dir_ + "/" + kContactsFileName;
  ContactSpillReader contacts;
  std::uint64_t contacts_first = 0, contact_records = 0;
  // Whatever keeps contacts.bin from matching (an I/O error included) refuses the resume as bad input.
  const Status opened = contacts.Open(contacts_path, study_.controllers.size(), &contacts_first, &contact_records);
  if (!opened.ok() || contacts_first != first) {
    return Status::BadInput("--resume refused: " +
                            (opened.ok() ? contacts_path + ": starts at another sample" : opened.message) +
                            "; a run of an older perch (without contacts.bin) cannot be resumed: use --force to start over");
  }
  const ChunkVisitor visit = [&](std::uint64_t chunk_first, std::uint64_t chunk_samples, std::string_view rows) {
    std::vector<RunResult> parsed;
    std::uint64_t n = 0;
    if (!ParseRecordRows(layout_, rows, chunk_first, &parsed, &n).ok() || n != chunk_samples) return false;
    if (std::any_of(parsed.begin(), parsed.end(), IsPreInvalidSampleRecord)) {
      redid_older_records_ = true;
      return false;  // ends the intact part here: redone as today's perch records it
    }
    contact_bytes_.clear();
    EncodeContactRecords(parsed, &contact_bytes_);
    if (!contacts.Matches(contact_bytes_)) return false;
    summary->Add(parsed);
    return true;
  };
  if (Status s = records_.Resume(dir_, RecordsCsvPreamble(layout_), identity, first, visit, &start_, &dropped_bytes_);
      !s.ok()) {
    return s.code == StatusCode::kBadInput ? s.Prefixed("--resume refused") : s;
  }
  if (Status s = contacts_.Reopen(contacts_path, first, study_.controllers.size(), start_); !s.ok()) return s;
  // A folder of a perch before identity.json gains one: its study was just found to be this one.
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(output_->Path(kIdentityFileName), ec))) {
    if (Status s = WriteFolderIdentity(*output_, study_, study_.input_files, {}); !s.ok()) return s;
  }
  resumed_ = true;
  return Status::Ok();
}

Status RunFolder::Start(const std::string& identity, std::uint64_t first) {
  // contacts.bin whatever --records says: the summary's envelopes and failures.csv come from it.
  if (Status s = WriteStudyAndIdentity(*output_, study_); !s.ok()) return s;
  if (Status s = output_->Claim(kContactsFileName); !s.ok()) return s;
  if (Status s = contacts_.Create(dir_ + "/" + kContactsFileName, first, study_.controllers.size()); !s.ok()) return s;
  if (format_ == RecordsFormat::kNone) return Status::Ok();
  const std::string file = RecordsFileName(format_);
  TableSchema schema = RecordsSchema(layout_);
  if (format_ == RecordsFormat::kFailures) schema.description += " --records failures: the rows with success = 0 only.";
  if (Status s = output_->WriteFile(SchemaSidecarPath(file), TableSchemaJson(schema)); !s.ok()) return s;
  if (Status s = output_->ClaimAll({file, kChunksFileName}); !s.ok()) return s;
  return records_.Create(dir_, RecordsCsvPreamble(layout_), identity, first);
}

void RunFolder::Encode(std::uint64_t first, std::span<const Perturbation> perturbations,
                       std::span<const RunResult> results, std::string* bytes) {
  FormatRecordRows(layout_, first, perturbations, results, bytes);
}

Status RunFolder::Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results,
                         std::uint64_t* samples) {
  return ParseRecordRows(layout_, bytes, first, results, samples);
}

Status RunFolder::Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
                        std::span<const RunResult> results) {
  // The contact records first: the records chunk's manifest line is what makes a block done.
  contact_bytes_.clear();
  EncodeContactRecords(results, &contact_bytes_);
  if (Status s = contacts_.Append(contact_bytes_); !s.ok()) return s;
  if (format_ == RecordsFormat::kNone) return Status::Ok();
  if (format_ != RecordsFormat::kFailures) return records_.Append(first, samples, bytes);
  failing_rows_.clear();
  FailingRecordRows(layout_, bytes, &failing_rows_);
  return records_.Append(first, samples, failing_rows_);
}

Status FinishSummary(OutputFolder* output, const Study& study, bool write_failures, McSummary* summary) {
  const std::string contacts = output->Path(kContactsFileName);
  if (Status envelopes = summary->SetContactEnvelopes(ContactScan(contacts, study.controllers.size()));
      !envelopes.ok()) {
    return Status::Failure("the contact envelope: " + envelopes.message);
  }
  if (!write_failures) return Status::Ok();
  std::uint64_t rows = 0;
  if (Status s = output->WriteFile(SchemaSidecarPath(kFailuresFileName), TableSchemaJson(FailuresSchema())); !s.ok()) {
    return s;
  }
  if (Status s = output->Claim(kFailuresFileName); !s.ok()) return s;
  if (Status s = WriteFailuresCsv(contacts, study, output->Path(kFailuresFileName), &rows); !s.ok()) return s;
  if (rows != FailureCount(*summary)) {
    return Status::Internal(output->Path(kFailuresFileName) + ": " + std::to_string(rows) +
                            " rows, the summary counts " + std::to_string(FailureCount(*summary)) + " failed runs");
  }
  return Status::Ok();
}

Status RunFolder::WriteResults(const std::string& name, const nlohmann::json& results, const RunInfo& run_info) {
  if (Status s = output_->WriteFile(name, results.dump(2) + "\n"); !s.ok()) return s;
  return WriteRunInfo(*output_, run_info);
}

SummaryProvenance McProvenance(const Study& study, const McRange& range, bool complete,
                               const std::string& engine_version) {
  SummaryProvenance provenance;
  provenance.config_hash = ConfigHash(study.resolved_yaml);
  provenance.engine_version = engine_version;
  provenance.seed = study.monte_carlo.seed;
  provenance.sampler = range.cases_only ? "cases" : ToString(study.monte_carlo.sampler);
  provenance.samples_requested = range.samples;
  provenance.complete = complete;
  return provenance;
}

namespace {

// The run folder as the store of RunMonteCarloStudy (engine/monte_carlo.h): the RunFolder is made once
// the columns are known (its record layout needs them), on every rank (each encodes its blocks).
class FolderStore : public McStore {
 public:
  FolderStore(const Study& study, const McFolderOptions& options, OutputFolder* output)
      : study_(study), options_(options), output_(output) {}

  void Prepare(const std::vector<PerturbationTarget>& columns) override {
    columns_ = columns;
    folder_ = std::make_unique<RunFolder>(study_, columns_);
  }
  Status Open(const McRange& range, McSummary* summary, std::uint64_t* start) override {
    const RecordsFormat records = options_.folder.records;
    if (options_.run.shard_count > 0 && !KeepsEveryRow(records)) {
      return Status::BadInput("--shard with --records " + ToString(records) +
                              ": perch merge rebuilds the statistics from every shard's rows. Use --records csv "
                              "or csv.zst for shards");
    }
    const std::string identity =
        RunIdentity(ConfigHash(study_.resolved_yaml), study_.input_files, range, options_.run, records);
    const Status status = folder_->Open(options_.folder, identity, range.first, summary, output_);
    *start = folder_->start();
    opened_ = status.ok();
    return status;
  }
  Status Close(McSummary* summary) override {
    if (Status s = folder_->Close(); !s.ok()) return s;
    // The envelope from contacts.bin; a shard's failures.csv is perch merge's to write.
    return FinishSummary(output_, study_, options_.run.shard_count == 0, summary);
  }
  void Encode(std::uint64_t first, std::span<const Perturbation> perturbations, std::span<const RunResult> results,
              std::string* bytes) override {
    folder_->Encode(first, perturbations, results, bytes);
  }
  Status Decode(std::uint64_t first, const std::string& bytes, std::vector<RunResult>* results,
                std::uint64_t* samples) override {
    return folder_->Decode(first, bytes, results, samples);
  }
  Status Store(std::uint64_t first, std::uint64_t samples, const std::string& bytes,
               std::span<const RunResult> results) override {
    return folder_->Store(first, samples, bytes, results);
  }

  RunFolder* folder() const { return folder_.get(); }
  bool opened() const { return opened_; }
  const std::vector<PerturbationTarget>& columns() const { return columns_; }

 private:
  const Study& study_;
  const McFolderOptions& options_;
  OutputFolder* output_;
  std::vector<PerturbationTarget> columns_;
  std::unique_ptr<RunFolder> folder_;
  bool opened_ = false;
};

// A shard's statistics are only a part: shard.json says what the shard is, perch merge does the rest.
nlohmann::json ShardJson(const Study& study, const McOptions& options, const McRange& range,
                         const std::vector<PerturbationTarget>& columns, const SummaryProvenance& provenance,
                         std::uint64_t done) {
  ShardInfo shard;
  shard.shard = options.shard_index;
  shard.shards = options.shard_count;
  shard.first_sample = range.first;
  shard.end_sample = range.end;
  shard.complete = done == range.end;
  shard.study = study.name;
  for (const ControllerSpec& c : study.controllers) shard.controllers.push_back({c.name, c.type});
  shard.columns = columns;
  shard.provenance = provenance;
  return ToJson(shard);
}

// summary.json, or a shard's shard.json.
nlohmann::json ResultsJson(const Study& study, const McOptions& options, const McStudyRun& run,
                           const std::vector<PerturbationTarget>& columns, const McSummary& summary,
                           const SummaryProvenance& provenance) {
  if (options.shard_count > 0) return ShardJson(study, options, run.range, columns, provenance, run.report.done);
  nlohmann::json results = SummaryJson(summary, provenance);
  if (options.until_halfwidth > 0.0) {
    // Beside "complete": a run can be whole (complete) and still not have met its target.
    results["target_reached"] = run.report.stopped_by_halfwidth;
    results["until_halfwidth"] = {{"target", options.until_halfwidth},
                                  {"max_samples", options.max_samples},
                                  {"samples_used", run.report.done}};
  }
  return results;
}

RunInfo McRunInfo(const Study& study, const McStudyRun& run, const RunFolder& folder, int ranks) {
  RunInfo info;
  info.command = "perch mc";
  info.wall_seconds = run.report.wall_seconds;
  info.threads = run.report.threads;
  info.ranks = ranks;
  info.samples = run.report.done - run.range.first;
  info.samples_run_now = run.report.done - run.start;
  info.variants = study.controllers.size();
  if (folder.resumed()) info.resumed_from_sample = run.start;
  info.torn_bytes_dropped = folder.dropped_bytes();
  info.interrupted = run.report.interrupted;
  // getrusage's peak, summary and failures.csv included; under mpirun the writing rank's.
  info.max_rss_bytes = MaxResidentBytes();
  info.max_rss_of = ranks > 1 ? "rank 0 (the rank that stores, summarises and writes)" : "this process";
  return info;
}

}  // namespace

Status RunMonteCarloIntoFolder(const Study& study, const McFolderOptions& options, McFolderSummary* out) {
  *out = McFolderSummary{};
  OutputFolder own_output;
  OutputFolder* output = options.output != nullptr ? options.output : &own_output;
  FolderStore store(study, options, output);
  McSummary summary(study);
  McStudyRun run;
  const Status status = RunMonteCarloStudy(study, options.run, &store, &summary, &run);
  out->writer = run.root;
  out->range = run.range;
  out->ran = store.opened();
  if (!status.ok() || !run.root) return status;
  const RunFolder& folder = *store.folder();
  const SummaryProvenance provenance = McProvenance(study, run.range, !run.report.interrupted, options.engine_version);
  const int ranks = options.run.ranks != nullptr ? options.run.ranks->size() : 1;
  out->info = McRunInfo(study, run, folder, ranks);
  const std::string name = options.run.shard_count > 0 ? "shard.json" : "summary.json";
  if (Status s = store.folder()->WriteResults(
          name, ResultsJson(study, options.run, run, store.columns(), summary, provenance), out->info);
      !s.ok()) {
    return s;
  }
  out->resumed_from = run.start;
  out->samples_done = run.report.done;
  out->resumed = folder.resumed();
  out->dropped_bytes = folder.dropped_bytes();
  out->redid_older_records = folder.redid_older_records();
  out->interrupted = run.report.interrupted;
  out->stopped_by_halfwidth = run.report.stopped_by_halfwidth;
  out->summary_text = SummaryText(summary);
  if (run.report.interrupted) return Status::Stopped("interrupted: partial results, marked incomplete");
  if (options.run.until_halfwidth > 0.0 && !run.report.stopped_by_halfwidth) {
    return Status::TargetNotReached("--until-halfwidth: not reached after " + std::to_string(run.report.done) +
                                    " samples (the --max-samples cap)");
  }
  return Status::Ok();
}

}  // namespace perch
