#include "reports/files/contact_spill.h"

#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include <unistd.h>

#include "engine/contact_quantities.h"
#include "engine/mc_summary.h"
#include "engine/success.h"
#include "reports/files/output_files.h"

namespace perch {
namespace {

static_assert(std::endian::native == std::endian::little, "contacts.bin is written little-endian");
static_assert(kContactQuantityCount * sizeof(double) + 8 == kContactRecordBytes);
static_assert(kCriterionCount <= 16, "the failing criteria are 16 bits of a record");

constexpr char kMagic[] = "perch contacts 1\n";
constexpr std::uint8_t kContactFlag = 1, kSuccessFlag = 2;
constexpr std::size_t kRecordsPerRead = 8192;  // 448 KiB per read

struct ContactRecord {
  ContactValues values{};
  OutcomeKind outcome = OutcomeKind::kContact;
  bool contact = false;
  bool success = false;
  std::uint16_t failing = 0;
};

void PutBytes(const void* data, std::size_t size, std::string* bytes) {
  bytes->append(static_cast<const char*>(data), size);
}

ContactRecord DecodeRecord(const char* at) {
  ContactRecord r;
  std::memcpy(r.values.data(), at, sizeof(r.values));
  at += sizeof(r.values);
  r.outcome = static_cast<OutcomeKind>(static_cast<std::uint8_t>(at[0]));
  r.contact = (at[1] & kContactFlag) != 0;
  r.success = (at[1] & kSuccessFlag) != 0;
  std::memcpy(&r.failing, at + 2, sizeof(r.failing));
  return r;
}

std::string Header(std::uint64_t first_sample, std::uint64_t controllers) {
  std::string header(32, '\0');
  std::memcpy(header.data(), kMagic, sizeof(kMagic) - 1);
  const std::uint64_t fields[4] = {first_sample, controllers, kContactRecordBytes, 0};
  PutBytes(fields, sizeof(fields), &header);
  return header;
}

std::string IoError(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

}  // namespace

void EncodeContactRecords(std::span<const RunResult> results, std::string* bytes) {
  for (const RunResult& r : results) {
    ContactValues values{};
    if (r.verdict.contact) values = ContactQuantities(r.outcome);
    PutBytes(values.data(), sizeof(values), bytes);
    const auto failing = static_cast<std::uint16_t>(FailingCriteria(r.verdict));
    const std::uint8_t tail[2] = {static_cast<std::uint8_t>(r.outcome.kind),
                                  static_cast<std::uint8_t>((r.verdict.contact ? kContactFlag : 0) |
                                                            (r.verdict.success ? kSuccessFlag : 0))};
    PutBytes(tail, sizeof(tail), bytes);
    PutBytes(&failing, sizeof(failing), bytes);
    const std::uint32_t zero = 0;
    PutBytes(&zero, sizeof(zero), bytes);
  }
}

ContactSpill::~ContactSpill() {
  if (file_ != nullptr) std::fclose(file_);
}

Status ContactSpill::Create(const std::string& path, std::uint64_t first_sample, std::uint64_t controllers) {
  path_ = path;
  if (Status s = WriteFileAtomically(path, Header(first_sample, controllers)); !s.ok()) return s;
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) return Status::Failure(IoError(path, "cannot open for appending"));
  return Status::Ok();
}

Status ContactSpill::Reopen(const std::string& path, std::uint64_t first_sample, std::uint64_t controllers,
                            std::uint64_t next_sample) {
  path_ = path;
  {
    ContactSpillReader reader;
    std::uint64_t first = 0, records = 0;
    if (Status s = reader.Open(path, controllers, &first, &records); !s.ok()) return s;
    const std::uint64_t wanted = (next_sample - first_sample) * controllers;
    if (first != first_sample || records < wanted) {
      return Status::BadInput(path + ": holds records of samples from " + std::to_string(first) + " for " +
                              std::to_string(records / controllers) + " samples, expected from " +
                              std::to_string(first_sample) + " for at least " +
                              std::to_string(next_sample - first_sample));
    }
    const auto size = static_cast<off_t>(kContactHeaderBytes + wanted * kContactRecordBytes);
    if (::truncate(path.c_str(), size) != 0) {
      return Status::Failure(IoError(path, "cannot cut off the records after the last intact chunk"));
    }
  }
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) return Status::Failure(IoError(path, "cannot open for appending"));
  return Status::Ok();
}

Status ContactSpill::Append(std::string_view records) {
  if (std::fwrite(records.data(), 1, records.size(), file_) != records.size() || std::fflush(file_) != 0) {
    return Status::Failure(IoError(path_, "write failed"));
  }
  if (::fdatasync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS) {
    return Status::Failure(IoError(path_, "flush to disk failed"));
  }
  return Status::Ok();
}

Status ContactSpill::Close() {
  if (file_ == nullptr) return Status::Ok();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok ? Status::Ok() : Status::Failure(IoError(path_, "close failed"));
}

ContactSpillReader::~ContactSpillReader() {
  if (file_ != nullptr) std::fclose(file_);
}

Status ContactSpillReader::Open(const std::string& path, std::uint64_t controllers, std::uint64_t* first_sample,
                                std::uint64_t* records) {
  path_ = path;
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (!std::filesystem::is_regular_file(status)) {
    return Status::BadInput(path + ": " + (std::filesystem::exists(status) ? "not a regular file" : "missing") +
                            " (expected the contact quantities of the run, written by perch mc beside records.csv)");
  }
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr || ec) return Status::Failure(IoError(path, "cannot open for reading"));
  std::string header(kContactHeaderBytes, '\0');
  if (size < kContactHeaderBytes || std::fread(header.data(), 1, header.size(), file_) != header.size() ||
      header.compare(0, sizeof(kMagic) - 1, kMagic) != 0) {
    return Status::BadInput(path + ": not a perch contacts file (expected the header \"perch contacts 1\")");
  }
  std::uint64_t fields[4];
  std::memcpy(fields, header.data() + 32, sizeof(fields));
  if (fields[1] != controllers || fields[2] != kContactRecordBytes) {
    return Status::BadInput(path + ": records of " + std::to_string(fields[1]) + " controllers of " +
                            std::to_string(fields[2]) + " bytes, expected " + std::to_string(controllers) + " of " +
                            std::to_string(kContactRecordBytes));
  }
  *first_sample = fields[0];
  *records = (size - kContactHeaderBytes) / kContactRecordBytes;
  return Status::Ok();
}

Status ContactSpillReader::Read(std::size_t bytes, std::string* out) {
  out->resize(bytes);
  const std::size_t got = std::fread(out->data(), 1, bytes, file_);
  if (got == bytes) return Status::Ok();
  if (std::ferror(file_)) return Status::Failure(path_ + ": read failed: " + std::string(std::strerror(errno)));
  return Status::BadInput(path_ + ": ends early (expected " + std::to_string(bytes - got) + " more bytes)");
}

bool ContactSpillReader::Matches(std::string_view expected) {
  return Read(expected.size(), &buffer_).ok() && buffer_ == expected;
}

RepeatableScan ContactScan(const std::string& path, std::uint64_t controllers) {
  return [path, controllers](const StreamChunkVisitor& visit) {
    ContactSpillReader reader;
    std::uint64_t first = 0, records = 0;
    if (Status s = reader.Open(path, controllers, &first, &records); !s.ok()) return s;
    std::vector<std::vector<double>> streams(controllers * kContactQuantityCount);
    std::string bytes;
    for (std::uint64_t done = 0; done < records;) {
      const std::uint64_t n = std::min<std::uint64_t>(kRecordsPerRead, records - done);
      if (Status s = reader.Read(n * kContactRecordBytes, &bytes); !s.ok()) return s;
      for (auto& s : streams) s.clear();
      for (std::uint64_t i = 0; i < n; ++i) {
        const ContactRecord r = DecodeRecord(bytes.data() + i * kContactRecordBytes);
        if (!r.contact) continue;
        const std::uint64_t k = (done + i) % controllers;
        for (std::size_t q = 0; q < kContactQuantityCount; ++q) streams[ContactStream(k, q)].push_back(r.values[q]);
      }
      for (std::size_t s = 0; s < streams.size(); ++s) visit(s, streams[s]);
      done += n;
    }
    return Status::Ok();
  };
}

TableSchema FailuresSchema() {
  TableSchema schema;
  schema.name = "perch failures";
  schema.version = kFailuresSchemaVersion;
  schema.description = "One row per run (sample and controller) that did not succeed, in sample order.";
  schema.primary_key = {"sample", "controller"};
  schema.fields.push_back({"sample", "integer", "sample index", "", {}});
  schema.fields.push_back({"controller", "string", "controller variant name", "", {}});
  schema.fields.push_back({"outcome", "string", "how the run ended", "", {}});
  schema.fields.push_back({"criteria", "string",
                           "the failing success criteria joined by ';', or no_contact, or invalid_sample", "", {}});
  return schema;
}

Status WriteFailuresCsv(const std::string& path, const Study& study, const std::string& out_path,
                        std::uint64_t* rows) {
  const std::uint64_t controllers = study.controllers.size();
  ContactSpillReader reader;
  std::uint64_t first = 0, records = 0;
  if (Status s = reader.Open(path, controllers, &first, &records); !s.ok()) return s;
  AtomicFileWriter out;
  if (Status s = out.Open(out_path); !s.ok()) return s;
  std::string text = CsvHeader(FailuresSchema()) + "\n";
  std::string bytes;
  *rows = 0;
  for (std::uint64_t done = 0; done < records;) {
    const std::uint64_t n = std::min<std::uint64_t>(kRecordsPerRead, records - done);
    if (Status s = reader.Read(n * kContactRecordBytes, &bytes); !s.ok()) return s;
    for (std::uint64_t i = 0; i < n; ++i) {
      const ContactRecord r = DecodeRecord(bytes.data() + i * kContactRecordBytes);
      if (r.success) continue;
      const std::uint64_t index = done + i;
      text += std::to_string(first + index / controllers) + ',' + study.controllers[index % controllers].name + ',' +
              ToString(r.outcome) + ',';
      text += FailureText(r.outcome, r.contact, r.failing);
      text += '\n';
      ++*rows;
    }
    if (Status s = out.Append(text); !s.ok()) return s;
    text.clear();
    done += n;
  }
  if (Status s = out.Append(text); !s.ok()) return s;
  return out.Commit();
}

}  // namespace perch
