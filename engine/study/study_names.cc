#include "engine/study/study_names.h"

#include <algorithm>
#include <cstdio>
#include <string_view>

namespace perch {

namespace {

// The length of the well-formed UTF-8 sequence at name[i] (RFC 3629: no overlong form, no surrogate,
// nothing above U+10FFFF), or 0 when the bytes there are not one.
std::size_t Utf8SequenceLength(const std::string& name, std::size_t i) {
  const auto byte = [&](std::size_t k) { return k < name.size() ? static_cast<unsigned char>(name[k]) : 0u; };
  const unsigned lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned low = 0x80, high = 0xbf;  // the range of the second byte
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    if (lead == 0xe0) low = 0xa0;
    if (lead == 0xed) high = 0x9f;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    if (lead == 0xf0) low = 0x90;
    if (lead == 0xf4) high = 0x8f;
  } else {
    return 0;
  }
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  }
  return length;
}

// A C0 or C1 control character or DEL at name[i], given the sequence's length there: C1 (U+0080 to
// U+009F) is written 0xc2 0x80 ... 0xc2 0x9f.
bool IsControl(const std::string& name, std::size_t i, std::size_t length) {
  const auto c = static_cast<unsigned char>(name[i]);
  if (length == 1) return c < 0x20 || c == 0x7f;
  return length == 2 && c == 0xc2 && static_cast<unsigned char>(name[i + 1]) <= 0x9f;
}

}  // namespace

std::string ShowName(const std::string& name) {
  std::string shown;
  for (std::size_t i = 0; i < name.size();) {
    const std::size_t length = Utf8SequenceLength(name, i);
    if (length > 0 && !IsControl(name, i, length)) {
      shown += name.substr(i, length);
      i += length;
      continue;
    }
    // A control character or a byte that is not UTF-8, shown byte by byte so a terminal shows it.
    for (std::size_t k = 0; k < std::max<std::size_t>(length, 1); ++k) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", static_cast<unsigned char>(name[i + k]));
      shown += hex;
    }
    i += std::max<std::size_t>(length, 1);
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
  // Valid UTF-8 first: the JSON writers refuse anything else (it would end as an internal error).
  for (std::size_t i = 0; i < name.size();) {
    const std::size_t length = Utf8SequenceLength(name, i);
    if (length == 0) return "valid UTF-8 (it is written to JSON files), not byte " + ShowName(name.substr(i, 1));
    const auto c = static_cast<unsigned char>(name[i]);
    if (IsControl(name, i, length) ||
        (length == 1 && std::string_view("/\\,\"'").find(static_cast<char>(c)) != std::string_view::npos)) {
      return "no slash, backslash, comma, quote or control character (it names files and CSV fields)";
    }
    i += length;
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
