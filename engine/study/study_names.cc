#include "engine/study/study_names.h"

#include <cstdio>
#include <string_view>

namespace perch {

std::string ShowName(const std::string& name) {
  std::string shown;
  for (const unsigned char c : name) {
    if (c >= 0x20 && c != 0x7f) {
      shown += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      shown += hex;
    }
  }
  return shown;
}

std::string NameViolation(const std::string& name) {
  if (name.empty()) return "a non-empty name";
  if (name.size() > kMaxNameBytes) {
    return "at most " + std::to_string(kMaxNameBytes) + " bytes (it names files and folders), not " +
           std::to_string(name.size());
  }
  if (name == "." || name == "..") return "not . or .. (it names files and folders)";
  for (const unsigned char c : name) {
    if (c < 0x20 || c == 0x7f || std::string_view("/\\,\"'").find(static_cast<char>(c)) != std::string_view::npos) {
      return "no slash, backslash, comma, quote or control character (it names files and CSV fields)";
    }
  }
  return "";
}

void RequireName(const ConfigMap& map, const std::string& key, const std::string& what, const std::string& name) {
  const std::string violation = NameViolation(name);
  if (!violation.empty()) map.Fail(key, what + " = " + ShowName(name) + ". Violated constraint: " + violation);
}

void RequireNewName(const ConfigMap& map, const std::string& key, const std::string& kind, const std::string& name,
                    std::set<std::string>* seen) {
  if (!seen->insert(name).second) map.Fail(key, kind + " name " + name + " is used twice");
}

}  // namespace perch
