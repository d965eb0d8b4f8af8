// contacts.bin, the run folder's binary side file of the contact quantities: one 56-byte record per
// run (sample x controller, in sample order), written beside every records chunk whatever records.csv
// holds, so that the contact envelope's exact order statistics (McSummary::SetContactEnvelopes) and
// failures.csv come from a scan of it in bounded memory, after a run, a resume or a merge alike.
//
// Layout (the machine's byte order; every machine perch runs on is little-endian):
//   header, 64 bytes: "perch contacts 1\n" padded with '\0' to 32 bytes, then uint64 first_sample,
//   uint64 controllers, uint64 record_bytes (56), uint64 0.
//   record, 56 bytes: double u_mps, w_mps, pitch_rad, q_radps, z_m, time_s (the contact quantities,
//   engine/contact_quantities.h; 0 without contact), uint8 outcome (OutcomeKind), uint8 flags
//   (bit 0 contact, bit 1 success), uint16 failing criteria among contacts (bit c: Criterion c),
//   uint32 0.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include "engine/core/statistics.h"
#include "engine/core/status.h"
#include "engine/run.h"
#include "engine/study/study.h"
#include "reports/forms/summary_report.h"  // kFailuresFileName
#include "reports/forms/table_schema.h"

namespace perch {

inline constexpr const char* kContactsFileName = "contacts.bin";
inline constexpr std::size_t kContactRecordBytes = 56;
inline constexpr std::size_t kContactHeaderBytes = 64;

// The records of a block's results (results[j * controllers + k]), appended to *bytes.
void EncodeContactRecords(std::span<const RunResult> results, std::string* bytes);

// Appends records to contacts.bin; each Append is on disk before it returns (before the records
// chunk that names the same samples), so a kill leaves contacts.bin at least as long as the chunks.
class ContactSpill {
 public:
  ContactSpill() = default;
  ~ContactSpill();
  ContactSpill(const ContactSpill&) = delete;
  ContactSpill& operator=(const ContactSpill&) = delete;

  // A new file with its header (replacing one).
  Status Create(const std::string& path, std::uint64_t first_sample, std::uint64_t controllers);
  // An existing file, cut to the records of samples [first_sample, next_sample) and opened for
  // appending; bad input when its header is not this run's or it is shorter than that.
  Status Reopen(const std::string& path, std::uint64_t first_sample, std::uint64_t controllers,
                std::uint64_t next_sample);
  Status Append(std::string_view records);
  Status Close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// Reads contacts.bin in order, record bytes at a time.
class ContactSpillReader {
 public:
  ContactSpillReader() = default;
  ~ContactSpillReader();
  ContactSpillReader(const ContactSpillReader&) = delete;
  ContactSpillReader& operator=(const ContactSpillReader&) = delete;

  // Opens and checks the header: `controllers` controllers; *first_sample and *records from it.
  // Bad input when the file is missing or not such a file, a failure on I/O.
  Status Open(const std::string& path, std::uint64_t controllers, std::uint64_t* first_sample,
              std::uint64_t* records);
  // The next `bytes` bytes (a whole number of records); bad input when the file ends before.
  Status Read(std::size_t bytes, std::string* out);
  // True when the next bytes are `expected` (the records of rows read back from records.csv).
  bool Matches(std::string_view expected);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

// The scan McSummary::SetContactEnvelopes reads: every contact record of `path`, stream
// ContactStream(k, q), chunk by chunk.
RepeatableScan ContactScan(const std::string& path, std::uint64_t controllers);

inline constexpr int kFailuresSchemaVersion = 1;
// failures.csv's columns (its header and its sidecar failures.schema.json).
TableSchema FailuresSchema();

// failures.csv at `out_path` from `path`: one row per run that did not succeed, in sample order,
// "sample,controller,outcome,criteria" (criteria: the failing criteria joined by ';', no_contact, or
// invalid_sample), the header on the first line. Written whole or not at all. *rows: the row count.
Status WriteFailuresCsv(const std::string& path, const Study& study, const std::string& out_path,
                        std::uint64_t* rows);

}  // namespace perch
