// Writing result files so that a reader never sees half of one: each file is written to a
// temporary name in the same folder, flushed, and renamed over the target.
#pragma once

#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace perch {

// Creates `dir` (and parents) when missing. A failure naming the path and the reason; bad input when
// `dir` exists and is not a folder.
Status EnsureDirectory(const std::string& dir);

// Writes `content` to `path` atomically (temporary file + rename). A failure (disk full,
// permissions) leaves `path` as it was. An existing `path` that is not a regular file (a FIFO,
// device, symlink or folder) is refused as bad input and left alone.
Status WriteFileAtomically(const std::string& path, const std::string& content);

// The same for a file written piece by piece (failures.csv of 10^7 samples): Open, Append as often
// as needed, then Commit, which renames it into place. Destroyed before Commit, it removes the
// temporary and leaves `path` as it was.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  Status Open(const std::string& path);
  Status Append(std::string_view bytes);
  Status Commit();

 private:
  void Discard();
  std::string path_;
  std::string temporary_;
  int fd_ = -1;
};

}  // namespace perch
