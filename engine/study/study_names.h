// The rules for the names a study gives (its own, its controllers', its cases'): they become folder
// and file names (perch-out/<study>, simulate's trace files) and unquoted fields of records.csv and
// cases.csv. Shared by the section readers and the cases-file reader.
#pragma once

#include <cstddef>
#include <set>
#include <string>

#include "engine/core/config_reader.h"

namespace perch {

// A file name holds 255 bytes, and perch adds its own suffixes: 100 is the limit.
constexpr std::size_t kMaxNameBytes = 100;

// A name as a message shows it: control bytes (a NUL, a line break) as \xNN.
std::string ShowName(const std::string& name);
// Empty when `name` is one plain path component that a CSV field holds unquoted; else the rule it breaks.
std::string NameViolation(const std::string& name);
// `what` (e.g. "controllers[1].name") names the value in the message; the throw points at `key` of `map`.
void RequireName(const ConfigMap& map, const std::string& key, const std::string& what, const std::string& name);
// Names must differ within one list (controllers, cases); `seen` holds the list's names so far.
void RequireNewName(const ConfigMap& map, const std::string& key, const std::string& kind, const std::string& name,
                    std::set<std::string>* seen);

}  // namespace perch
