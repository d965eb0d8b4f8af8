#include "engine/study/study_json.h"

#include <cstdio>
#include <regex>

#include <yaml-cpp/yaml.h>

namespace perch {
namespace {

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// A plain scalar as YAML 1.2's core schema types it; a quoted one is always text.
std::string Scalar(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return Quoted(text);
  if (text == "true" || text == "false") return text;
  if (text == "~" || text == "null" || text.empty()) return "null";
  static const std::regex kJsonNumber(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
  return std::regex_match(text, kJsonNumber) ? text : Quoted(text);
}

void Append(const YAML::Node& node, std::string* out) {
  if (node.IsMap()) {
    *out += '{';
    bool first = true;
    for (const auto& entry : node) {
      *out += (first ? "" : ", ") + Quoted(entry.first.Scalar()) + ": ";
      Append(entry.second, out);
      first = false;
    }
    *out += '}';
  } else if (node.IsSequence()) {
    *out += '[';
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i > 0) *out += ", ";
      Append(node[i], out);
    }
    *out += ']';
  } else if (node.IsScalar()) {
    *out += Scalar(node);
  } else {
    *out += "null";
  }
}

}  // namespace

std::string ResolvedStudyJson(const Study& study) {
  std::string out;
  Append(YAML::Load(study.resolved_yaml), &out);
  return out;
}

}  // namespace perch
