#include "reports/records_checkpoint.h"

#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "engine/core/hash.h"
#include "reports/output_files.h"
#include "engine/core/text_file.h"

namespace perch {
namespace {

constexpr const char* kChunksComment =
    "# perch records.chunks 1: the chunks of records.csv, each line \"chunk FIRST_SAMPLE SAMPLES END_BYTE "
    "FNV1A64\" written after the chunk's bytes were flushed to disk; a resume keeps the chunks whose line is "
    "complete and whose bytes match\n";

std::string ChunkLine(std::uint64_t first, std::uint64_t samples, std::uint64_t end, std::uint64_t hash) {
  char line[128];
  std::snprintf(line, sizeof(line), "chunk %" PRIu64 " %" PRIu64 " %" PRIu64 " %016" PRIx64 "\n", first, samples,
                end, hash);
  return line;
}

std::string IoError(const std::string& path, const char* what) {
  std::string text = path + ": " + what + ": " + std::strerror(errno);
  if (errno == ENOSPC || errno == EDQUOT || errno == EFBIG) {
    text += ". The records written so far are intact; free space and rerun with --resume to continue";
  }
  return text;
}

enum class ScanStatus { kOk, kIncompatible, kIoError };

// records.chunks of `dir`, whole (a regular file of at most kDataFileLimitBytes).
bool ReadManifest(const std::string& dir, std::string* text, std::string* error) {
  const std::string path = dir + "/" + kChunksFileName;
  const FileRead read = ReadFile(path, kDataFileLimitBytes, text);
  if (read == FileRead::kOk) return true;
  *error = (read == FileRead::kCannotOpen ? path + ": missing or unreadable"
                                          : FileReadMessage(read, path, kDataFileLimitBytes)) +
           ", so " + dir + " holds no resumable perch run";
  return false;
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

// records.csv must be a regular file that holds at least the header the manifest's run wrote.
bool CheckRecordsFile(const std::string& path, const std::string& preamble, std::string* error) {
  const FileRead kind = CheckRegularFile(path);
  if (kind == FileRead::kCannotOpen) {
    *error = path + ": missing beside its " + kChunksFileName + ", so the run's records are gone; use --force to "
                    "start over";
    return false;
  }
  if (kind != FileRead::kOk) {
    *error = FileReadMessage(kind, path, kDataFileLimitBytes);
    return false;
  }
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (!ec && size < preamble.size()) {
    *error = path + ": " + (size == 0 ? std::string("empty (0 bytes)") : "only " + std::to_string(size) + " bytes") +
             ", shorter than its comment and header lines: the file was truncated or replaced; use --force to start "
             "over";
    return false;
  }
  return true;
}

struct ScanResult {
  std::string identity;
  std::string good_manifest;  // comment, run line and the intact chunk lines
  std::uint64_t good_end = 0;  // byte offset after the last intact chunk
  std::uint64_t next_sample = 0;
  std::uint64_t records_size = 0;
  bool all_intact = true;  // every manifest line intact and no bytes after the last chunk
};

ScanStatus ScanChunks(const std::string& dir, const std::string& preamble, std::uint64_t first_sample,
                      const ChunkVisitor& visit, ScanResult* scan, std::string* error) {
  const std::string records_path = dir + "/" + kRecordsFileName;
  const std::string chunks_path = dir + "/" + kChunksFileName;
  std::string text;
  if (!ReadManifest(dir, &text, error) || !CheckRecordsFile(records_path, preamble, error)) {
    return ScanStatus::kIncompatible;
  }
  std::FILE* records = std::fopen(records_path.c_str(), "rb");
  if (records == nullptr) {
    *error = records_path + ": cannot open for reading: " + std::strerror(errno);
    return ScanStatus::kIncompatible;
  }
  std::error_code ec;
  scan->records_size = std::filesystem::file_size(records_path, ec);
  std::string bytes(preamble.size(), '\0');
  const bool preamble_ok =
      std::fread(bytes.data(), 1, bytes.size(), records) == bytes.size() && bytes == preamble;
  std::size_t pos = 0;
  std::vector<std::string_view> lines;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      scan->all_intact = false;  // a torn last line: ignored
      break;
    }
    lines.push_back(std::string_view(text).substr(pos, nl - pos));
    pos = nl + 1;
  }
  if (lines.size() < 2 || !lines[0].starts_with("# perch records.chunks 1") || !lines[1].starts_with("run ")) {
    std::fclose(records);
    *error = chunks_path + ": not a perch records.chunks file (version 1)";
    return ScanStatus::kIncompatible;
  }
  if (!preamble_ok) {
    std::fclose(records);
    *error = records_path + ": its header differs from this study's (other perturbation columns?)";
    return ScanStatus::kIncompatible;
  }
  scan->identity = std::string(lines[1].substr(4));
  scan->good_manifest = std::string(kChunksComment) + "run " + scan->identity + "\n";
  scan->good_end = preamble.size();
  scan->next_sample = first_sample;
  std::string chunk;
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
    if (std::fread(chunk.data(), 1, chunk.size(), records) != chunk.size() || Fnv1a64(chunk) != hash ||
        !visit(first, samples, chunk)) {
      scan->all_intact = false;
      break;
    }
    scan->good_manifest += line + "\n";
    scan->good_end = end;
    scan->next_sample = first + samples;
  }
  if (scan->records_size != scan->good_end) scan->all_intact = false;
  std::fclose(records);
  return ScanStatus::kOk;
}

}  // namespace

bool ReadRunIdentity(const std::string& dir, std::string* identity, std::string* error) {
  std::string manifest;
  if (!ReadManifest(dir, &manifest, error)) return false;
  *identity = ManifestIdentity(manifest);
  if (identity->empty()) {
    *error = dir + "/" + kChunksFileName + ": not a perch records.chunks file (version 1)";
    return false;
  }
  return true;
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

bool RecordsCheckpoint::OpenForAppend(std::string* error) {
  records_ = std::fopen(records_path_.c_str(), "ab");
  if (records_ == nullptr) {
    *error = IoError(records_path_, "cannot open for appending");
    return false;
  }
  chunks_ = std::fopen(chunks_path_.c_str(), "ab");
  if (chunks_ == nullptr) {
    *error = IoError(chunks_path_, "cannot open for appending");
    return false;
  }
  return true;
}

bool RecordsCheckpoint::Create(const std::string& dir, const std::string& preamble, const std::string& identity,
                               std::uint64_t first_sample, std::string* error) {
  records_path_ = dir + "/" + kRecordsFileName;
  chunks_path_ = dir + "/" + kChunksFileName;
  // The manifest first: a records.csv without one is never taken for a resumable run.
  if (!WriteFileAtomically(chunks_path_, std::string(kChunksComment) + "run " + identity + "\n", error) ||
      !WriteFileAtomically(records_path_, preamble, error)) {
    return false;
  }
  end_offset_ = preamble.size();
  next_sample_ = first_sample;
  return OpenForAppend(error);
}

bool RecordsCheckpoint::Resume(const std::string& dir, const std::string& preamble, const std::string& identity,
                               std::uint64_t first_sample, const ChunkVisitor& visit, std::uint64_t* next_sample,
                               std::uint64_t* dropped_bytes, bool* incompatible, std::string* error) {
  records_path_ = dir + "/" + kRecordsFileName;
  chunks_path_ = dir + "/" + kChunksFileName;
  *incompatible = false;
  ScanResult scan;
  // The identity is compared before any chunk is visited, so a different run is refused cheaply.
  {
    std::string manifest;
    if (!ReadManifest(dir, &manifest, error)) {
      *incompatible = true;
      return false;
    }
    const std::string theirs = ManifestIdentity(manifest);
    if (!theirs.empty() && theirs != identity) {
      std::istringstream words(identity);
      for (std::string word; words >> word;) {
        const std::string key = word.substr(0, word.find('='));
        const std::string value = IdentityValue(theirs, key);
        if (key + "=" + value != word) {
          *error = dir + " was started with " + key + " = " + (value.empty() ? "(none)" : value) +
                   ", this run has " + key + " = " + word.substr(key.size() + 1) +
                   ". A resume must repeat the run's options; use --force to start over";
          *incompatible = true;
          return false;
        }
      }
      *error = dir + ": " + kChunksFileName + " names a different run (" + theirs + "); use --force to start over";
      *incompatible = true;
      return false;
    }
  }
  const ScanStatus status = ScanChunks(dir, preamble, first_sample, visit, &scan, error);
  if (status != ScanStatus::kOk) {
    *incompatible = status == ScanStatus::kIncompatible;
    return false;
  }
  *dropped_bytes = scan.records_size - scan.good_end;
  if (!scan.all_intact) {
    // Cut the torn tail off both files before appending.
    if (::truncate(records_path_.c_str(), static_cast<off_t>(scan.good_end)) != 0) {
      *error = IoError(records_path_, "cannot cut off the torn chunk");
      return false;
    }
    if (!WriteFileAtomically(chunks_path_, scan.good_manifest, error)) return false;
  }
  end_offset_ = scan.good_end;
  next_sample_ = scan.next_sample;
  *next_sample = scan.next_sample;
  return OpenForAppend(error);
}

bool RecordsCheckpoint::Append(std::uint64_t first_sample, std::uint64_t samples, std::string_view rows,
                               std::string* error) {
  if (first_sample != next_sample_) {
    *error = records_path_ + ": internal error: chunk starts at sample " + std::to_string(first_sample) +
             ", expected " + std::to_string(next_sample_);
    return false;
  }
  if (std::fwrite(rows.data(), 1, rows.size(), records_) != rows.size() || std::fflush(records_) != 0) {
    *error = IoError(records_path_, "write failed");
    return false;
  }
  // On disk before the manifest names it, so a named chunk survives a power cut too.
  if (::fdatasync(::fileno(records_)) != 0 && errno != EINVAL && errno != EROFS) {
    *error = IoError(records_path_, "flush to disk failed");
    return false;
  }
  end_offset_ += rows.size();
  const std::string line = ChunkLine(first_sample, samples, end_offset_, Fnv1a64(rows));
  if (std::fwrite(line.data(), 1, line.size(), chunks_) != line.size() || std::fflush(chunks_) != 0) {
    *error = IoError(chunks_path_, "write failed");
    return false;
  }
  next_sample_ = first_sample + samples;
  return true;
}

bool RecordsCheckpoint::Close(std::string* error) {
  bool ok = true;
  for (std::FILE** file : {&records_, &chunks_}) {
    if (*file == nullptr) continue;
    if (std::fclose(*file) != 0 && ok) {
      *error = IoError(file == &records_ ? records_path_ : chunks_path_, "close failed");
      ok = false;
    }
    *file = nullptr;
  }
  return ok;
}

bool ReadCheckpointedRecords(const std::string& dir, const std::string& preamble, const ChunkVisitor& visit,
                             std::string* identity, std::uint64_t* end_sample, std::string* error) {
  ScanResult scan;
  // The identity names the first sample; read it before scanning so chunk order can be checked.
  std::string manifest;
  if (!ReadManifest(dir, &manifest, error)) return false;
  std::uint64_t first_sample = 0;
  const std::string first = IdentityValue(ManifestIdentity(manifest), "first");
  if (!first.empty()) std::from_chars(first.data(), first.data() + first.size(), first_sample);
  if (ScanChunks(dir, preamble, first_sample, visit, &scan, error) != ScanStatus::kOk) return false;
  if (!scan.all_intact) {
    *error = dir + "/" + kRecordsFileName + ": damaged or unfinished after byte " + std::to_string(scan.good_end) +
             " (sample " + std::to_string(scan.next_sample) + "); rerun that shard with --resume";
    return false;
  }
  *identity = scan.identity;
  *end_sample = scan.next_sample;
  return true;
}

}  // namespace perch
