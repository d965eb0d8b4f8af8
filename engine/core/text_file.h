// Reading a whole file into memory, the one way perch does it (studies, baselines, resolved
// studies, shard descriptions, chunk manifests). Callers word their own messages.
#pragma once

#include <string>

namespace perch {

enum class FileRead { kOk, kCannotOpen, kReadError };

// The bytes of `path` in *text (untouched unless kOk).
FileRead ReadFile(const std::string& path, std::string* text);

// ReadFile(path, text) == FileRead::kOk.
inline bool ReadWholeFile(const std::string& path, std::string* text) { return ReadFile(path, text) == FileRead::kOk; }

}  // namespace perch
