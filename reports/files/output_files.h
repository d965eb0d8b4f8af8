// Writing result files so that a reader never sees half of one: each file is written to a
// temporary name in the same folder, flushed, and renamed over the target.
#pragma once

#include <string>
#include <string_view>

namespace perch {

// Creates `dir` (and parents) when missing. False with *error naming the path and the reason.
bool EnsureDirectory(const std::string& dir, std::string* error);

// Writes `content` to `path` atomically (temporary file + rename). False with *error on failure
// (disk full, permissions), in which case `path` is left as it was. An existing `path` that is not
// a regular file (a FIFO, device, symlink or folder) is refused and left alone.
bool WriteFileAtomically(const std::string& path, const std::string& content, std::string* error);

// The same for a file written piece by piece (failures.csv of 10^7 samples): Open, Append as often
// as needed, then Commit, which renames it into place. Destroyed before Commit, it removes the
// temporary and leaves `path` as it was.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  bool Open(const std::string& path, std::string* error);
  bool Append(std::string_view bytes, std::string* error);
  bool Commit(std::string* error);

 private:
  void Discard();
  std::string path_;
  std::string temporary_;
  int fd_ = -1;
};

}  // namespace perch
