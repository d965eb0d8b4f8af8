// Reading a whole file into memory, the one way perch does it (studies, cases files, baselines,
// resolved studies, shard descriptions, chunk manifests). Only a regular file of at most the caller's
// size limit is read: a FIFO, a device (/dev/zero), a folder or an oversized file is refused before a
// byte is read, so no input can hang perch or exhaust its memory. Callers word their own messages
// for a missing file; FileReadMessage words the rest.
#pragma once

#include <cstdint>
#include <string>

namespace perch {

enum class FileRead { kOk, kCannotOpen, kNotRegular, kTooLarge, kReadError };

// The size limits of what perch reads whole, by kind of file.
inline constexpr std::uint64_t kStudyFileLimitBytes = std::uint64_t{64} << 20;  // a study YAML: 64 MiB
inline constexpr std::uint64_t kDataFileLimitBytes = std::uint64_t{4} << 30;    // cases file, baseline, resume file: 4 GiB

// The bytes of `path` in *text (untouched unless kOk). Opens without blocking (a FIFO with no writer
// does not wait), then refuses anything but a regular file of at most `limit_bytes` bytes.
FileRead ReadFile(const std::string& path, std::uint64_t limit_bytes, std::string* text);

// "PATH: MESSAGE" for a result other than kOk: what `path` is and what was expected.
std::string FileReadMessage(FileRead result, const std::string& path, std::uint64_t limit_bytes);

// Why `path` does not open for reading now, in the system's words ("No such file or directory",
// "Permission denied"); empty when it opens.
std::string OpenFailureReason(const std::string& path);

// Checks that `path` is a regular file without reading it (files read piecewise, like records.csv):
// kOk, kCannotOpen or kNotRegular.
FileRead CheckRegularFile(const std::string& path);

// ReadFile(path, limit_bytes, text) == FileRead::kOk.
inline bool ReadWholeFile(const std::string& path, std::uint64_t limit_bytes, std::string* text) {
  return ReadFile(path, limit_bytes, text) == FileRead::kOk;
}

}  // namespace perch
