#include "reports/files/mc_merge.h"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "engine/core/text_file.h"
#include "engine/mc_summary.h"
#include "engine/study/study_reader.h"
#include "reports/files/contact_spill.h"
#include "reports/files/folder_identity.h"
#include "reports/files/output_folder.h"
#include "reports/files/records_checkpoint.h"
#include "reports/files/records_csv.h"
#include "reports/files/run_folder.h"
#include "reports/files/run_info.h"
#include "reports/files/shard_info.h"
#include "reports/forms/summary_report.h"

namespace perch {
namespace {

struct Shard {
  std::string dir;
  ShardInfo info;
  std::string resolved_yaml;
  std::vector<InputFile> inputs;  // as its identity.json records them
};

Status ReadShard(const std::string& dir, Shard* shard) {
  shard->dir = dir;
  std::string text;
  if (Status s = CheckRecordsVersion(dir); !s.ok()) return s.Prefixed("merge refused");
  if (const FileRead read = ReadFile(dir + "/shard.json", kDataFileLimitBytes, &text); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, dir + "/shard.json", kDataFileLimitBytes) + ". Is " + dir +
                            " a finished `perch mc --shard K/N` folder?");
  }
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    return Status::BadInput(dir + "/shard.json: not a perch shard description");
  }
  if (Status s = FromJson(json, &shard->info); !s.ok()) return s.Prefixed(dir + "/shard.json");
  if (!shard->info.complete) {
    return Status::BadInput(dir + ": shard " + std::to_string(shard->info.shard) +
                            " is not complete; rerun it with --resume, then merge");
  }
  std::string unchecked;  // a shard of an older perch has no identity.json: the shards are still compared
  if (Status s = CheckFolderIdentity(dir, &unchecked); !s.ok()) return s.Prefixed("merge refused");
  if (Status s = ReadIdentityInputs(dir, &shard->inputs); !s.ok()) return s.Prefixed("merge refused");
  const std::string resolved = dir + "/study.resolved.yaml";
  if (const FileRead read = ReadFile(resolved, kStudyFileLimitBytes, &shard->resolved_yaml); read != FileRead::kOk) {
    return Status::BadInput(FileReadMessage(read, resolved, kStudyFileLimitBytes));
  }
  return Status::Ok();
}

// The first field of shard.json's run identity (RunIdentityFields) in which `s` differs from `head`,
// among the perch fields (the shard count and engine version) or the others, as "KEY = A (DIR) vs
// B (DIR)"; empty when none differs.
std::string FieldDifference(const Shard& s, const Shard& head, bool perch_fields) {
  const auto fields = RunIdentityFields(s.info);
  const auto head_fields = RunIdentityFields(head.info);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const bool of_perch = fields[i].first == "shards" || fields[i].first == "engine_version";
    if (of_perch != perch_fields || fields[i].second == head_fields[i].second) continue;
    return fields[i].first + " = " + head_fields[i].second + " (" + head.dir + ") vs " + fields[i].second + " (" +
           s.dir + ")";
  }
  return "";
}

// Every shard of one run, each once, sorted by index.
Status CheckShardSet(const std::vector<Shard>& shards) {
  if (shards.empty()) return Status::BadInput("no shard folders given");
  const Shard& head = shards.front();
  for (const Shard& s : shards) {
    // The studies are compared before the config hash: their difference names the key
    // (monte_carlo.seed: 1 (DIR) vs 5 (DIR)) where the hashes would only say that they differ.
    std::string difference = FieldDifference(s, head, true);
    if (difference.empty()) {
      difference = DescribeStudyDifference(head.resolved_yaml, s.resolved_yaml, head.dir, s.dir);
      if (!difference.empty()) difference = "their study.resolved.yaml differ: " + difference;
    }
    if (difference.empty()) difference = FieldDifference(s, head, false);
    if (difference.empty()) difference = InputsDifference(head.inputs, head.dir, s.inputs, s.dir);
    if (!difference.empty()) {
      return Status::BadInput(s.dir + " and " + head.dir + " are shards of different runs: " + difference);
    }
  }
  for (std::size_t i = 1; i < shards.size(); ++i) {
    if (shards[i].info.shard == shards[i - 1].info.shard) {
      return Status::BadInput("shard " + std::to_string(shards[i].info.shard) + " is given twice (" +
                              shards[i - 1].dir + ", " + shards[i].dir + ")");
    }
  }
  // Each shard index is in 1..shards (FromJson) and given once: the run is whole when all are here.
  const std::int64_t count = head.info.shards;
  const std::int64_t absent = count - static_cast<std::int64_t>(shards.size());
  if (absent > 0) {
    constexpr int kListed = 10;  // a count of 2^31 - 1 must not list two billion numbers
    std::string missing;
    int listed = 0;
    for (std::int64_t k = 1, i = 0; k <= count && listed < kListed; ++k) {
      if (i < static_cast<std::int64_t>(shards.size()) && shards[i].info.shard == k) ++i;
      else missing += (listed++ == 0 ? "" : ", ") + std::to_string(k);
    }
    if (absent > kListed) missing += ", ... (" + std::to_string(absent) + " in all)";
    return Status::BadInput("shard(s) " + missing + " of " + std::to_string(count) + " missing: " + head.dir +
                            "/shard.json says the run has " + std::to_string(count) + " shards, " +
                            std::to_string(shards.size()) + " given");
  }
  return Status::Ok();
}

// The study the shards ran, from their (identical) study.resolved.yaml: the summary reports its
// dispersions and flight computers, which shard.json does not carry. Its variants must be the
// shard's.
Status LoadShardStudy(const Shard& head, Study* study) {
  const std::string file = head.dir + "/study.resolved.yaml";
  if (const Status loaded = LoadStudyFromText(head.resolved_yaml, file, study); !loaded.ok()) {
    return Status::BadInput(file + ": the shards' study does not load: " + loaded.message);
  }
  bool same = study->name == head.info.study && study->controllers.size() == head.info.controllers.size();
  for (std::size_t k = 0; same && k < study->controllers.size(); ++k) {
    same = study->controllers[k].name == head.info.controllers[k].name &&
           study->controllers[k].type == head.info.controllers[k].type;
  }
  if (!same) return Status::BadInput(file + ": its study name or controllers differ from " + head.dir + "/shard.json");
  // Its plugins are loaded again from their paths: the code must be the code the shards ran.
  if (Status s = CheckInputsAsRecorded(head.dir, study->input_files); !s.ok()) return s.Prefixed("merge refused");
  return Status::Ok();
}

// Appends every shard's chunks, in order, to *records, their contact records to *contacts and
// their rows to *summary; with all null, only checks them (every checksum and row, and that each
// shard's contacts.bin holds its rows' contact records), as merge does before it touches the
// output folder.
Status CopyRecords(const std::vector<Shard>& shards, const RecordsLayout& layout, const std::string& preamble,
                   RecordsCheckpoint* records, ContactSpill* contacts, McSummary* summary) {
  std::uint64_t next = 0;
  for (const Shard& s : shards) {
    if (s.info.first_sample != next) {
      return Status::BadInput(s.dir + ": shard " + std::to_string(s.info.shard) + " starts at sample " +
                              std::to_string(s.info.first_sample) + ", expected " + std::to_string(next));
    }
    std::string shard_identity, parse_error, contact_bytes;
    std::uint64_t shard_end = 0;
    ContactSpillReader shard_contacts;
    std::uint64_t contacts_first = 0, contact_records = 0;
    const std::string contacts_path = s.dir + "/" + kContactsFileName;
    // A shard that cannot be read, whatever the reason, is the merge's bad input (exit 2).
    if (Status opened = shard_contacts.Open(contacts_path, layout.controller_names.size(), &contacts_first,
                                            &contact_records);
        !opened.ok()) {
      return Status::BadInput(opened.message);
    }
    if (contacts_first != s.info.first_sample ||
        contact_records != (s.info.end_sample - s.info.first_sample) * layout.controller_names.size()) {
      return Status::BadInput(contacts_path + ": holds " + std::to_string(contact_records) + " records from sample " +
                              std::to_string(contacts_first) + ", expected those of samples [" +
                              std::to_string(s.info.first_sample) + ", " + std::to_string(s.info.end_sample) + ")");
    }
    Status written;  // a write into the output that failed (the visit's false is then not the shard's fault)
    const ChunkVisitor visit = [&](std::uint64_t chunk_first, std::uint64_t chunk_samples, std::string_view rows) {
      std::vector<RunResult> parsed;
      std::uint64_t n = 0;
      if (Status p = ParseRecordRows(layout, rows, chunk_first, &parsed, &n); !p.ok() || n != chunk_samples) {
        if (!p.ok()) parse_error = p.message;
        return false;
      }
      contact_bytes.clear();
      EncodeContactRecords(parsed, &contact_bytes);
      if (!shard_contacts.Matches(contact_bytes)) {
        parse_error = contacts_path + ": its records of samples from " + std::to_string(chunk_first) +
                      " differ from records.csv's";
        return false;
      }
      if (contacts != nullptr && !(written = contacts->Append(contact_bytes)).ok()) return false;
      if (summary != nullptr) summary->Add(parsed);
      if (records != nullptr && !(written = records->Append(chunk_first, chunk_samples, rows)).ok()) return false;
      return true;
    };
    if (Status read = ReadCheckpointedRecords(s.dir, preamble, visit, &shard_identity, &shard_end); !read.ok()) {
      if (!written.ok()) return written;
      return Status::BadInput(read.message + (parse_error.empty() ? "" : " (" + parse_error + ")"));
    }
    if (shard_end != s.info.end_sample) {
      return Status::BadInput(s.dir + ": records end at sample " + std::to_string(shard_end) + ", shard.json says " +
                              std::to_string(s.info.end_sample));
    }
    next = s.info.end_sample;
  }
  const std::uint64_t samples = shards.front().info.provenance.samples_requested;
  if (next != samples) {
    return Status::BadInput("the shards cover samples [0, " + std::to_string(next) + ") of " + std::to_string(samples));
  }
  return Status::Ok();
}

// The merge; *writing is set once the output folder is open, after which a failure is the output's.
MergeResult Merge(const MergeOptions& options, bool* writing) {
  const auto started = std::chrono::steady_clock::now();
  MergeResult result;
  std::vector<Shard> shards;
  for (const std::string& dir : options.shard_dirs) {
    Shard s;
    if (result.status = ReadShard(dir, &s); !result.status.ok()) return result;
    shards.push_back(std::move(s));
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.info.shard < b.info.shard; });
  if (result.status = CheckShardSet(shards); !result.status.ok()) return result;
  const Shard& head = shards.front();

  Study study;
  if (result.status = LoadShardStudy(head, &study); !result.status.ok()) return result;
  const RecordsLayout layout = MakeRecordsLayout(study, head.info.columns);
  const std::string preamble = RecordsCsvPreamble(layout);
  const std::uint64_t samples = head.info.provenance.samples_requested;
  // Every shard's records checked before the output folder is opened (and, with --force, cleared).
  if (result.status = CopyRecords(shards, layout, preamble, nullptr, nullptr, nullptr); !result.status.ok()) {
    return result;
  }
  OutputFolder out;
  OutputFolderOptions out_options;
  out_options.dir = options.out_dir;
  out_options.command = "perch merge";
  out_options.force = options.force;
  out_options.inputs = options.shard_dirs;
  // The merged records in the first shard's format (csv or csv.zst: a shard keeps every row).
  std::string head_identity;
  if (result.status = ReadRunIdentity(head.dir, &head_identity); !result.status.ok()) return result;
  const RecordsFormat format = RecordsFormatOf(head_identity);
  const std::string records_file = RecordsFileName(format);
  const std::string schema_file = SchemaSidecarPath(kRecordsFileName);
  out_options.writes = {records_file,      schema_file,    kChunksFileName, kContactsFileName, kFailuresFileName,
                        SchemaSidecarPath(kFailuresFileName), kResolvedStudyFileName, kIdentityFileName,
                        "summary.json",    "run_info.json"};
  if (result.status = out.Open(out_options); !result.status.ok()) return result;
  *writing = true;
  RecordsCheckpoint records;
  records.SetFullDiskAdvice("");  // MergeShards says what to do: --resume is perch mc's
  ContactSpill contacts;
  if (result.status = out.WriteFile(schema_file, TableSchemaJson(RecordsSchema(layout)));
      !result.status.ok()) {
    return result;
  }
  if (result.status = out.ClaimAll({records_file, kChunksFileName, kContactsFileName}); !result.status.ok()) {
    return result;
  }
  if (result.status = contacts.Create(out.Path(kContactsFileName), 0, study.controllers.size());
      !result.status.ok()) {
    return result;
  }
  const std::string identity = "config=" + head.info.provenance.config_hash + " first=0 end=" +
                               std::to_string(samples) + " merged=" + std::to_string(head.info.shards) +
                               (format != RecordsFormat::kCsv ? " records=" + ToString(format) : "");
  if (result.status = records.Create(options.out_dir, preamble, identity, 0); !result.status.ok()) return result;
  McSummary summary(study);
  if (result.status = CopyRecords(shards, layout, preamble, &records, &contacts, &summary); !result.status.ok()) {
    return result;
  }
  if (result.status = records.Close(); !result.status.ok()) return result;
  if (result.status = contacts.Close(); !result.status.ok()) return result;
  if (result.status = FinishSummary(&out, study, true, &summary); !result.status.ok()) return result;
  SummaryProvenance provenance = head.info.provenance;
  provenance.complete = true;
  RunInfo info;
  info.command = "perch merge";
  info.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  info.threads = 1;
  info.samples = samples;
  info.variants = study.controllers.size();
  info.merged_from = options.shard_dirs;
  info.max_rss_bytes = MaxResidentBytes();
  info.max_rss_of = "this perch merge process";
  if (result.status = WriteStudyAndIdentity(out, study, head.inputs); !result.status.ok()) return result;
  for (const auto& [name, content] :
       {std::pair<std::string, std::string>{"summary.json", SummaryJson(summary, provenance).dump(2) + "\n"},
        {"run_info.json", info.ToJson().dump(2) + "\n"}}) {
    if (result.status = out.WriteFile(name, content); !result.status.ok()) return result;
  }
  result.summary_text = SummaryText(summary);
  return result;
}

}  // namespace

MergeResult MergeShards(const MergeOptions& options) {
  bool writing = false;
  MergeResult result = Merge(options, &writing);
  // A write into the output that failed (a full disk, say) is the output's, never a shard's: every
  // shard was read intact before the folder was opened, and none is written.
  if (writing && result.status.code == StatusCode::kFailure) {
    result.status.message = "writing the merged folder " + options.out_dir + " failed: " + result.status.message +
                            ". The shards are intact; mend the cause (free space) and run perch merge again, with "
                            "--force to replace what was written";
  }
  return result;
}

}  // namespace perch
