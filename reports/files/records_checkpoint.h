// Checkpointed records: the records file is appended in chunks (one batch block each); each chunk's
// bytes are flushed to disk before a line naming its samples, end offset and FNV-1a checksum is
// appended to the sidecar records.chunks. The records file itself stays a plain CSV (records.csv,
// failing_records.csv) or a concatenation of independent zstd frames, the header one and then one
// per chunk (records.csv.zst, reports/files/zstd_frames.h), which zstd and pandas read as one stream.
// After a kill at any point, the chunks whose line is complete and whose bytes match are kept,
// anything after them (a torn chunk or frame, a torn line) is cut off, and the run continues from
// the first missing sample. Which file a run writes is its identity's "records=" word (none: csv).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

#include "engine/core/enum_names.h"
#include "engine/core/status.h"

namespace perch {

inline constexpr const char* kRecordsFileName = "records.csv";
inline constexpr const char* kChunksFileName = "records.chunks";
// 2: the records' header on the first line (records schema 2); 1 had a "#" comment line above it.
inline constexpr int kChunksVersion = 2;

// What `perch mc --records` keeps: every row (csv, csv.zst), the failing rows only, or none.
enum class RecordsFormat { kCsv, kCsvZst, kFailures, kNone };
inline constexpr EnumName<RecordsFormat> kRecordsFormatNames[] = {{RecordsFormat::kCsv, "csv"},
                                                                  {RecordsFormat::kCsvZst, "csv.zst"},
                                                                  {RecordsFormat::kFailures, "failures"},
                                                                  {RecordsFormat::kNone, "none"}};
constexpr std::span<const EnumName<RecordsFormat>> NamesOf(RecordsFormat) { return kRecordsFormatNames; }
// The file of each format: records.csv, records.csv.zst, failing_records.csv; "" for none.
std::string RecordsFileName(RecordsFormat format);
// True for the formats that hold every row, from which a resume and a merge rebuild the statistics.
inline bool KeepsEveryRow(RecordsFormat format) {
  return format == RecordsFormat::kCsv || format == RecordsFormat::kCsvZst;
}
// The format an identity line names ("records=csv.zst"; csv without the word).
RecordsFormat RecordsFormatOf(const std::string& identity);

// Called with each intact chunk in order (first sample, sample count, its rows); returning false
// marks the chunk as damaged (its rows do not parse), which ends the intact part there.
using ChunkVisitor = std::function<bool(std::uint64_t first_sample, std::uint64_t samples, std::string_view rows)>;

class RecordsCheckpoint {
 public:
  RecordsCheckpoint() = default;
  ~RecordsCheckpoint();
  RecordsCheckpoint(const RecordsCheckpoint&) = delete;
  RecordsCheckpoint& operator=(const RecordsCheckpoint&) = delete;

  // Starts the records file with `preamble` (the header line) and records.chunks with the run's
  // `identity` (one line of "key=value" words; a resume must present the same), replacing both.
  Status Create(const std::string& dir, const std::string& preamble, const std::string& identity,
                std::uint64_t first_sample);

  // Re-opens both files of `dir` for appending after their last intact chunk, visiting every intact
  // chunk. *next_sample is the first sample still to run. Bad input when the folder holds no
  // resumable records or was started by a different run, a failure on I/O.
  Status Resume(const std::string& dir, const std::string& preamble, const std::string& identity,
                std::uint64_t first_sample, const ChunkVisitor& visit, std::uint64_t* next_sample,
                std::uint64_t* dropped_bytes);

  // Appends the rows of samples [first_sample, first_sample + samples); they must follow the last
  // chunk (internal otherwise).
  Status Append(std::uint64_t first_sample, std::uint64_t samples, std::string_view rows);
  Status Close();

  // What a full disk's message (ENOSPC, EDQUOT, EFBIG) adds; by default that the chunks written so
  // far are intact and --resume continues (perch mc), "" for none (perch merge says its own).
  void SetFullDiskAdvice(std::string advice) { full_disk_advice_ = std::move(advice); }

 private:
  Status OpenForAppend();
  void SetPaths(const std::string& dir, const std::string& identity);

  std::string records_path_;
  std::string chunks_path_;
  std::FILE* records_ = nullptr;
  std::FILE* chunks_ = nullptr;
  std::uint64_t end_offset_ = 0;
  std::uint64_t next_sample_ = 0;
  bool compressed_ = false;  // one zstd frame per chunk
  std::string full_disk_advice_ =
      "The records written so far are intact; free space and rerun with --resume to continue";
};

// Reads a finished folder (a shard, for merging): every chunk must be intact, with no bytes after
// the last one. Sets *identity and *end_sample (one past the last sample). Bad input otherwise.
Status ReadCheckpointedRecords(const std::string& dir, const std::string& preamble, const ChunkVisitor& visit,
                               std::string* identity, std::uint64_t* end_sample);

// Bad input (what is wrong, what to do) when `dir` holds records another perch wrote: an older one
// (records.chunks version 1, records schema 1) or a newer one (a version above kChunksVersion); ok
// otherwise, a folder without records.chunks included.
Status CheckRecordsVersion(const std::string& dir);

// The identity of the run in `dir` (its records.chunks' run line). Bad input when there is none.
Status ReadRunIdentity(const std::string& dir, std::string* identity);

// The value of `key` in an identity line ("config=... first=0 ..."), empty when absent.
std::string IdentityValue(const std::string& identity, const std::string& key);

// The first word in which two identity lines differ: its key and both values ("" where the line has
// no such word); every field empty when the lines hold the same words.
struct IdentityChange {
  std::string key;
  std::string before;
  std::string now;
};
IdentityChange FirstIdentityChange(const std::string& before, const std::string& now);

}  // namespace perch
