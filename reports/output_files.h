// Writing result files so that a reader never sees half of one: each file is written to a
// temporary name in the same folder, flushed, and renamed over the target.
#pragma once

#include <string>

namespace perch {

// Creates `dir` (and parents) when missing. False with *error naming the path and the reason.
bool EnsureDirectory(const std::string& dir, std::string* error);

// Writes `content` to `path` atomically (temporary file + rename). False with *error on failure
// (disk full, permissions), in which case `path` is left as it was. An existing `path` that is not
// a regular file (a FIFO, device, symlink or folder) is refused and left alone.
bool WriteFileAtomically(const std::string& path, const std::string& content, std::string* error);

}  // namespace perch
