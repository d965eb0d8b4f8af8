#include "reports/files/records_checkpoint.h"

#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "engine/core/hash.h"
#include "reports/files/output_files.h"
#include "engine/core/text_file.h"
#include "reports/files/zstd_frames.h"

namespace perch {
namespace {

constexpr const char* kChunksComment =
    "# perch records.chunks 2: the chunks of the records file (records.csv; records.csv.zst: one zstd frame each), "
    "each line \"chunk FIRST_SAMPLE SAMPLES END_BYTE FNV1A64\" written after the chunk's bytes were flushed to "
    "disk; a resume keeps the chunks whose line is complete and whose bytes match\n";
constexpr std::string_view kChunksStart = "# perch records.chunks ";

// The refusal of a folder another perch wrote: an older one (records.chunks version 1: its records
// have a "#" comment line above the header) or a newer one (a version this perch does not know).
std::string OtherVersionMessage(const std::string& chunks_path, std::string_view first_line, int version) {
  if (version > kChunksVersion) {
    return chunks_path + ": written by a newer perch (version " + std::to_string(version) +
           "; this perch reads up to " + std::to_string(kChunksVersion) +
           ") and cannot continue or merge it. Use that perch, or start the run over with --force";
  }
  return chunks_path + ": \"" + std::string(first_line.substr(0, kChunksStart.size() + 1)) +
         "\": written by an older perch (records schema 1, a \"#\" comment line above the header); this perch "
         "writes records schema " + std::to_string(kChunksVersion) +
         " (the header on the first line, units in records.schema.json) and cannot continue or merge it. Finish "
         "the run with the perch that started it, or start it over with --force";
}

// The version a records.chunks' first line names ("# perch records.chunks N: ..."); -1 when the
// line is not one perch writes.
int ManifestVersion(std::string_view first_line) {
  if (!first_line.starts_with(kChunksStart)) return -1;
  const std::string_view rest = first_line.substr(kChunksStart.size());
  int version = -1;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), version);
  if (ec != std::errc() || version < 1 || (end != rest.data() + rest.size() && *end != ':')) return -1;
  return version;
}

// Bad input when `first_line` names a version other than this perch's (an unknown first line is
// left to the caller: "not a perch records.chunks file").
Status CheckManifestVersion(const std::string& chunks_path, std::string_view first_line) {
  const int version = ManifestVersion(first_line);
  if (version < 0 || version == kChunksVersion) return Status::Ok();
  return Status::BadInput(OtherVersionMessage(chunks_path, first_line, version));
}

// The bytes a records file stores for `text`: itself, or one zstd frame of it.
std::string Stored(std::string_view text, bool compressed) {
  return compressed ? CompressFrame(text) : std::string(text);
}

std::string ChunkLine(std::uint64_t first, std::uint64_t samples, std::uint64_t end, std::uint64_t hash) {
  char line[128];
  std::snprintf(line, sizeof(line), "chunk %" PRIu64 " %" PRIu64 " %" PRIu64 " %016" PRIx64 "\n", first, samples,
                end, hash);
  return line;
}

// `advice` follows a full disk's message (RecordsCheckpoint::SetFullDiskAdvice).
std::string IoError(const std::string& path, const char* what, const std::string& advice) {
  std::string text = path + ": " + what + ": " + std::strerror(errno);
  if (!advice.empty() && (errno == ENOSPC || errno == EDQUOT || errno == EFBIG)) text += ". " + advice;
  return text;
}

// records.chunks of `dir`, whole (a regular file of at most kDataFileLimitBytes); bad input otherwise.
Status ReadManifest(const std::string& dir, std::string* text) {
  const std::string path = dir + "/" + kChunksFileName;
  const FileRead read = ReadFile(path, kDataFileLimitBytes, text);
  if (read == FileRead::kOk) return Status::Ok();
  return Status::BadInput((read == FileRead::kCannotOpen ? path + ": missing or unreadable"
                                                         : FileReadMessage(read, path, kDataFileLimitBytes)) +
                          ", so " + dir + " holds no resumable perch run");
}

// The identity of a manifest's "run ..." line (its second line); empty when there is none.
std::string ManifestIdentity(const std::string& manifest) {
  const std::size_t first_end = manifest.find('\n');
  if (first_end == std::string::npos) return "";
  const std::size_t second_end = manifest.find('\n', first_end + 1);
  const std::string line = manifest.substr(first_end + 1, second_end == std::string::npos ? std::string::npos
                                                                                          : second_end - first_end - 1);
  return line.starts_with("run ") ? line.substr(4) : "";
}

// The records file must be a regular file that holds at least the header the manifest's run wrote.
Status CheckRecordsFile(const std::string& path, std::size_t header_bytes) {
  const FileRead kind = CheckRegularFile(path);
  if (kind == FileRead::kCannotOpen) {
    return Status::BadInput(path + ": missing beside its " + kChunksFileName +
                            ", so the run's records are gone; use --force to start over");
  }
  if (kind != FileRead::kOk) return Status::BadInput(FileReadMessage(kind, path, kDataFileLimitBytes));
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (!ec && size < header_bytes) {
    return Status::BadInput(path + ": " +
                            (size == 0 ? std::string("empty (0 bytes)") : "only " + std::to_string(size) + " bytes") +
                            ", shorter than its header: the file was truncated or replaced; use --force to start over");
  }
  return Status::Ok();
}

struct ScanResult {
  std::string identity;
  std::string good_manifest;  // comment, run line and the intact chunk lines
  std::uint64_t good_end = 0;  // byte offset after the last intact chunk
  std::uint64_t next_sample = 0;
  std::uint64_t records_size = 0;
  bool all_intact = true;  // every manifest line intact and no bytes after the last chunk
};

// The manifest's lines (a torn last line is left out, clearing *intact).
std::vector<std::string_view> ManifestLines(std::string_view text, bool* intact) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      *intact = false;
      break;
    }
    lines.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  return lines;
}

enum class Header { kMatches, kDiffers, kDamaged };

// Reads the stored header at the start of `records` and checks it is `preamble`; sets *end after it.
// kDamaged: a records.csv.zst whose first bytes are no whole zstd frame (cut short or not zstd),
// which says nothing about the study's columns.
Header ReadHeader(std::FILE* records, const std::string& preamble, bool compressed, std::uint64_t size,
                  std::uint64_t* end) {
  if (!compressed) {
    std::string bytes(preamble.size(), '\0');
    *end = preamble.size();
    return std::fread(bytes.data(), 1, bytes.size(), records) == bytes.size() && bytes == preamble ? Header::kMatches
                                                                                                  : Header::kDiffers;
  }
  // The header frame: at most its bound, then exactly its size (the file position must end there).
  std::string bytes(std::min<std::uint64_t>(size, CompressFrame(preamble).size() + 64), '\0');
  bytes.resize(std::fread(bytes.data(), 1, bytes.size(), records));
  const std::size_t frame = FirstFrameSize(bytes);
  std::string text;
  if (frame == 0 || !DecompressFrames(std::string_view(bytes).substr(0, frame), &text).ok()) return Header::kDamaged;
  if (text != preamble) return Header::kDiffers;
  *end = frame;
  return std::fseek(records, static_cast<long>(frame), SEEK_SET) == 0 ? Header::kMatches : Header::kDamaged;
}

// Every failure here is the folder's contents (bad input): a torn tail is no failure but !all_intact.
Status ScanChunks(const std::string& dir, const std::string& preamble, std::uint64_t first_sample,
                  const ChunkVisitor& visit, ScanResult* scan) {
  const std::string chunks_path = dir + "/" + kChunksFileName;
  std::string text;
  if (Status s = ReadManifest(dir, &text); !s.ok()) return s;
  const std::vector<std::string_view> lines = ManifestLines(text, &scan->all_intact);
  if (!lines.empty()) {
    if (Status s = CheckManifestVersion(chunks_path, lines[0]); !s.ok()) return s;
  }
  if (lines.size() < 2 || ManifestVersion(lines[0]) != kChunksVersion || !lines[1].starts_with("run ")) {
    return Status::BadInput(chunks_path + ": not a perch records.chunks file (version " +
                            std::to_string(kChunksVersion) + ")");
  }
  scan->identity = std::string(lines[1].substr(4));
  const RecordsFormat format = RecordsFormatOf(scan->identity);
  const bool compressed = format == RecordsFormat::kCsvZst;
  const std::string records_path = dir + "/" + RecordsFileName(format);
  if (Status s = CheckRecordsFile(records_path, compressed ? 1 : preamble.size()); !s.ok()) return s;
  std::FILE* records = std::fopen(records_path.c_str(), "rb");
  if (records == nullptr) return Status::BadInput(records_path + ": cannot open for reading: " + std::strerror(errno));
  std::error_code ec;
  scan->records_size = std::filesystem::file_size(records_path, ec);
  if (const Header header = ReadHeader(records, preamble, compressed, scan->records_size, &scan->good_end);
      header != Header::kMatches) {
    std::fclose(records);
    if (header == Header::kDamaged) {
      return Status::BadInput(records_path +
                              ": truncated or damaged: it does not start with a whole zstd frame of the records' "
                              "header (" + std::to_string(scan->records_size) +
                              " bytes in all; the file was cut short or replaced); use --force to start over");
    }
    return Status::BadInput(records_path + ": its header differs from this study's (other perturbation columns?)");
  }
  scan->good_manifest = std::string(kChunksComment) + "run " + scan->identity + "\n";
  scan->next_sample = first_sample;
  std::string chunk, rows;
  for (std::size_t i = 2; i < lines.size(); ++i) {
    std::uint64_t first = 0, samples = 0, end = 0, hash = 0;
    char tail = 0;
    const std::string line(lines[i]);
    const int n = std::sscanf(line.c_str(), "chunk %" SCNu64 " %" SCNu64 " %" SCNu64 " %" SCNx64 "%c", &first,
                              &samples, &end, &hash, &tail);
    if (n != 4 || first != scan->next_sample || end <= scan->good_end || end > scan->records_size) {
      scan->all_intact = false;
      break;
    }
    chunk.resize(end - scan->good_end);
    rows.clear();
    if (std::fread(chunk.data(), 1, chunk.size(), records) != chunk.size() || Fnv1a64(chunk) != hash ||
        (compressed && !DecompressFrames(chunk, &rows).ok()) || !visit(first, samples, compressed ? rows : chunk)) {
      scan->all_intact = false;
      break;
    }
    scan->good_manifest += line + "\n";
    scan->good_end = end;
    scan->next_sample = first + samples;
  }
  if (scan->records_size != scan->good_end) scan->all_intact = false;
  std::fclose(records);
  return Status::Ok();
}

}  // namespace

Status CheckRecordsVersion(const std::string& dir) {
  std::string manifest;
  if (ReadFile(dir + "/" + kChunksFileName, kDataFileLimitBytes, &manifest) != FileRead::kOk) return Status::Ok();
  const std::string_view first = std::string_view(manifest).substr(0, manifest.find('\n'));
  return CheckManifestVersion(dir + "/" + kChunksFileName, first);
}

Status ReadRunIdentity(const std::string& dir, std::string* identity) {
  std::string manifest;
  if (Status s = ReadManifest(dir, &manifest); !s.ok()) return s;
  *identity = ManifestIdentity(manifest);
  if (identity->empty()) {
    return Status::BadInput(dir + "/" + kChunksFileName + ": not a perch records.chunks file (version " +
                            std::to_string(kChunksVersion) + ")");
  }
  return Status::Ok();
}

std::string RecordsFileName(RecordsFormat format) {
  switch (format) {
    case RecordsFormat::kCsv: return kRecordsFileName;
    case RecordsFormat::kCsvZst: return "records.csv.zst";
    case RecordsFormat::kFailures: return "failing_records.csv";
    case RecordsFormat::kNone: break;
  }
  return "";
}

RecordsFormat RecordsFormatOf(const std::string& identity) {
  RecordsFormat format = RecordsFormat::kCsv;
  FromString(IdentityValue(identity, "records"), &format);
  return format;
}

IdentityChange FirstIdentityChange(const std::string& before, const std::string& now) {
  // now's words in order, then the words only `before` has (a run line of an older option set).
  for (const std::string* line : {&now, &before}) {
    std::istringstream words(*line);
    for (std::string word; words >> word;) {
      const std::string key = word.substr(0, word.find('='));
      IdentityChange change{key, IdentityValue(before, key), IdentityValue(now, key)};
      if (change.before != change.now) return change;
    }
  }
  return {};
}

std::string IdentityValue(const std::string& identity, const std::string& key) {
  std::istringstream words(identity);
  for (std::string word; words >> word;) {
    if (word.starts_with(key + "=")) return word.substr(key.size() + 1);
  }
  return "";
}

RecordsCheckpoint::~RecordsCheckpoint() {
  if (records_ != nullptr) std::fclose(records_);
  if (chunks_ != nullptr) std::fclose(chunks_);
}

Status RecordsCheckpoint::OpenForAppend() {
  records_ = std::fopen(records_path_.c_str(), "ab");
  if (records_ == nullptr) {
    return Status::Failure(IoError(records_path_, "cannot open for appending", full_disk_advice_));
  }
  chunks_ = std::fopen(chunks_path_.c_str(), "ab");
  if (chunks_ == nullptr) {
    return Status::Failure(IoError(chunks_path_, "cannot open for appending", full_disk_advice_));
  }
  return Status::Ok();
}

void RecordsCheckpoint::SetPaths(const std::string& dir, const std::string& identity) {
  const RecordsFormat format = RecordsFormatOf(identity);
  records_path_ = dir + "/" + RecordsFileName(format);
  chunks_path_ = dir + "/" + kChunksFileName;
  compressed_ = format == RecordsFormat::kCsvZst;
}

Status RecordsCheckpoint::Create(const std::string& dir, const std::string& preamble, const std::string& identity,
                                 std::uint64_t first_sample) {
  SetPaths(dir, identity);
  // The manifest first: a records file without one is never taken for a resumable run.
  const std::string header = Stored(preamble, compressed_);
  if (Status s = WriteFileAtomically(chunks_path_, std::string(kChunksComment) + "run " + identity + "\n"); !s.ok()) {
    return s;
  }
  if (Status s = WriteFileAtomically(records_path_, header); !s.ok()) return s;
  end_offset_ = header.size();
  next_sample_ = first_sample;
  return OpenForAppend();
}

Status RecordsCheckpoint::Resume(const std::string& dir, const std::string& preamble, const std::string& identity,
                                 std::uint64_t first_sample, const ChunkVisitor& visit, std::uint64_t* next_sample,
                                 std::uint64_t* dropped_bytes) {
  SetPaths(dir, identity);
  ScanResult scan;
  // The identity is compared before any chunk is visited, so a different run is refused cheaply.
  {
    std::string manifest;
    if (Status s = ReadManifest(dir, &manifest); !s.ok()) return s;
    const std::string theirs = ManifestIdentity(manifest);
    if (!theirs.empty() && theirs != identity) {
      const IdentityChange change = FirstIdentityChange(theirs, identity);
      if (!change.key.empty()) {
        return Status::BadInput(dir + " was started with " + change.key + " = " +
                                (change.before.empty() ? "(none)" : change.before) + ", this run has " + change.key +
                                " = " + (change.now.empty() ? "(none)" : change.now) +
                                ". A resume must repeat the run's options; use --force to start over");
      }
      return Status::BadInput(dir + ": " + kChunksFileName + " names a different run (" + theirs +
                              "); use --force to start over");
    }
  }
  if (Status s = ScanChunks(dir, preamble, first_sample, visit, &scan); !s.ok()) return s;
  *dropped_bytes = scan.records_size - scan.good_end;
  if (!scan.all_intact) {
    // Cut the torn tail off both files before appending.
    if (::truncate(records_path_.c_str(), static_cast<off_t>(scan.good_end)) != 0) {
      return Status::Failure(IoError(records_path_, "cannot cut off the torn chunk", full_disk_advice_));
    }
    if (Status s = WriteFileAtomically(chunks_path_, scan.good_manifest); !s.ok()) return s;
  }
  end_offset_ = scan.good_end;
  next_sample_ = scan.next_sample;
  *next_sample = scan.next_sample;
  return OpenForAppend();
}

Status RecordsCheckpoint::Append(std::uint64_t first_sample, std::uint64_t samples, std::string_view rows) {
  if (first_sample != next_sample_) {
    return Status::Internal(records_path_ + ": chunk starts at sample " +
                            std::to_string(first_sample) + ", expected " + std::to_string(next_sample_));
  }
  const std::string stored = Stored(rows, compressed_);
  if (std::fwrite(stored.data(), 1, stored.size(), records_) != stored.size() || std::fflush(records_) != 0) {
    return Status::Failure(IoError(records_path_, "write failed", full_disk_advice_));
  }
  // On disk before the manifest names it, so a named chunk survives a power cut too.
  if (::fdatasync(::fileno(records_)) != 0 && errno != EINVAL && errno != EROFS) {
    return Status::Failure(IoError(records_path_, "flush to disk failed", full_disk_advice_));
  }
  end_offset_ += stored.size();
  const std::string line = ChunkLine(first_sample, samples, end_offset_, Fnv1a64(stored));
  if (std::fwrite(line.data(), 1, line.size(), chunks_) != line.size() || std::fflush(chunks_) != 0) {
    return Status::Failure(IoError(chunks_path_, "write failed", full_disk_advice_));
  }
  next_sample_ = first_sample + samples;
  return Status::Ok();
}

Status RecordsCheckpoint::Close() {
  Status closed = Status::Ok();
  for (std::FILE** file : {&records_, &chunks_}) {
    if (*file == nullptr) continue;
    if (std::fclose(*file) != 0 && closed.ok()) {
      closed = Status::Failure(
          IoError(file == &records_ ? records_path_ : chunks_path_, "close failed", full_disk_advice_));
    }
    *file = nullptr;
  }
  return closed;
}

Status ReadCheckpointedRecords(const std::string& dir, const std::string& preamble, const ChunkVisitor& visit,
                               std::string* identity, std::uint64_t* end_sample) {
  ScanResult scan;
  // The identity names the first sample; read it before scanning so chunk order can be checked.
  std::string manifest;
  if (Status s = ReadManifest(dir, &manifest); !s.ok()) return s;
  std::uint64_t first_sample = 0;
  const std::string first = IdentityValue(ManifestIdentity(manifest), "first");
  if (!first.empty()) std::from_chars(first.data(), first.data() + first.size(), first_sample);
  if (Status s = ScanChunks(dir, preamble, first_sample, visit, &scan); !s.ok()) return s;
  if (!scan.all_intact) {
    return Status::BadInput(dir + "/" + RecordsFileName(RecordsFormatOf(scan.identity)) +
                            ": damaged or unfinished after byte " + std::to_string(scan.good_end) + " (sample " +
                            std::to_string(scan.next_sample) + "); rerun that shard with --resume");
  }
  *identity = scan.identity;
  *end_sample = scan.next_sample;
  return Status::Ok();
}

}  // namespace perch
