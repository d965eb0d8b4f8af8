// zstd (Debian's libzstd) for records.csv.zst: each checkpoint chunk is one independent frame, and
// the file is their concatenation, which `zstd -d`, python3-zstandard and pandas read as one stream.
// A frame is complete or absent: a resume cuts a torn last frame as it cuts a torn CSV line.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace perch {

// One zstd frame of `bytes` (level 3, content size and checksum in the frame). Deterministic: the
// same bytes give the same frame with the same libzstd.
std::string CompressFrame(std::string_view bytes);

// Decompresses `frames` (one or more whole frames) into *out; bad input (a file read back) for a
// torn or damaged frame.
Status DecompressFrames(std::string_view frames, std::string* out);

// The size of the first whole frame at the start of `bytes`; 0 when `bytes` does not start with one.
std::size_t FirstFrameSize(std::string_view bytes);

// Reads a CSV line by line, plain or zstd-compressed (a name ending in ".zst"), without holding the file.
class CsvLineReader {
 public:
  CsvLineReader() = default;
  ~CsvLineReader();
  CsvLineReader(const CsvLineReader&) = delete;
  CsvLineReader& operator=(const CsvLineReader&) = delete;

  bool Open(const std::string& path);
  // The next line without its newline; false at the end (or on a damaged frame).
  bool ReadLine(std::string* line);

 private:
  bool Fill();  // more decompressed bytes into buffer_; false at the end

  std::FILE* file_ = nullptr;
  void* stream_ = nullptr;  // ZSTD_DStream*, null for a plain file
  std::string input_;
  std::size_t input_pos_ = 0;
  std::string buffer_;
  std::size_t buffer_pos_ = 0;
  bool done_ = false;
  bool pending_ = false;
};

}  // namespace perch
