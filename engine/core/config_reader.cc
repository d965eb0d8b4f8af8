#include "engine/core/config_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "engine/core/format.h"

namespace perch {
namespace {

std::string LineOf(const YAML::Mark& mark) {
  return mark.line >= 0 ? std::to_string(mark.line + 1) : "?";
}

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "null";
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ":" + LineOf(e.mark) + ": YAML syntax error: " + e.msg);
  }
}

struct ConfigMap::Yaml {
  YAML::Node node;
  YAML::Node resolved;
  struct Entry {
    std::string key;
    YAML::Mark key_mark;
    YAML::Node value;
  };
  std::vector<Entry> entries;  // in file order
};

ConfigMap::~ConfigMap() = default;
const YAML::Node& ConfigMap::resolved() const { return yaml_->resolved; }
ConfigMap::ConfigMap(const ConfigMap& other)
    : yaml_(std::make_unique<Yaml>(*other.yaml_)), path_(other.path_), file_(other.file_), used_(other.used_) {}
ConfigMap::ConfigMap(ConfigMap&& other) noexcept = default;

ConfigMap::ConfigMap(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
                     YAML::Node resolved)
    : yaml_(std::make_unique<Yaml>(Yaml{node, resolved, {}})), path_(std::move(path)), file_(std::move(file)) {
  if (!yaml_->node || yaml_->node.IsNull()) return;
  if (!yaml_->node.IsMap()) {
    throw ConfigError(*file_ + ":" + LineOf(yaml_->node.Mark()) + ": " + (path_.empty() ? "the document" : path_) +
                      " is " + Describe(yaml_->node) + ". Expected a map of keys to values");
  }
  // yaml-cpp keeps repeated keys as separate entries and returns the first on lookup: catch them.
  for (const auto& entry : yaml_->node) {
    if (!entry.first.IsScalar()) {
      throw ConfigError(*file_ + ":" + LineOf(entry.first.Mark()) + ": a key in " +
                        (path_.empty() ? "the document" : path_) + " is not a plain name");
    }
    const std::string key = entry.first.Scalar();
    for (const Yaml::Entry& seen : yaml_->entries) {
      if (seen.key == key) {
        throw ConfigError(*file_ + ":" + LineOf(entry.first.Mark()) + ": duplicate key " + KeyPath(key) +
                          " (first given at line " + LineOf(seen.key_mark) + ")");
      }
    }
    yaml_->entries.push_back({key, entry.first.Mark(), entry.second});
  }
}

const YAML::Node* ConfigMap::Find(const std::string& key) const {
  for (const Yaml::Entry& entry : yaml_->entries) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

bool ConfigMap::Has(const std::string& key) const { return Find(key) != nullptr; }

void ConfigMap::MarkUsed(const std::string& key) {
  if (std::find(used_.begin(), used_.end(), key) == used_.end()) used_.push_back(key);
}

std::string ConfigMap::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string ConfigMap::Location(const std::string& key) const {
  for (const Yaml::Entry& entry : yaml_->entries) {
    if (entry.key == key) return *file_ + ":" + LineOf(entry.key_mark);
  }
  if (yaml_->node && yaml_->node.IsMap()) return *file_ + ":" + LineOf(yaml_->node.Mark());
  return *file_;
}

void ConfigMap::Fail(const std::string& key, const std::string& message) const {
  throw ConfigError(Location(key) + ": " + message);
}

void ConfigMap::Require(const std::string& key, bool ok, double value, const std::string& constraint) const {
  if (!ok) Fail(key, ViolatedConstraint(KeyPath(key), value, constraint));
}

void ConfigMap::Require(const std::string& key, bool ok, const std::string& value_text,
                        const std::string& constraint) const {
  if (!ok) Fail(key, KeyPath(key) + " = " + value_text + ". Violated constraint: " + constraint);
}

void ConfigMap::Read(const std::string& key, double* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    // engine/core/format.h parses every number a user writes: YAML 1.2's .nan and .inf are refused
    // as non-finite, 1e-400 as an underflow.
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    double parsed = 0.0;
    std::string why = "Expected a number";
    if (!node->IsScalar() || !ParseNumber(text, &parsed, &why)) Fail(key, KeyPath(key) + " = " + text + ". " + why);
    *value = parsed;
  }
  yaml_->resolved[key] = FormatDouble(*value);
}

void ConfigMap::Read(const std::string& key, bool* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    if (text == "true" || text == "True") {
      *value = true;
    } else if (text == "false" || text == "False") {
      *value = false;
    } else {
      Fail(key, KeyPath(key) + " = " + text + ". Expected true or false");
    }
  }
  yaml_->resolved[key] = *value;
}

void ConfigMap::Read(const std::string& key, std::int64_t* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    std::int64_t parsed = 0;
    std::string why = "Expected an integer";
    if (!node->IsScalar() || !ParseInteger(text, &parsed, &why)) Fail(key, KeyPath(key) + " = " + text + ". " + why);
    *value = parsed;
  }
  yaml_->resolved[key] = *value;
}

void ConfigMap::Read(const std::string& key, std::uint64_t* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    std::uint64_t parsed = 0;
    std::string why = "Expected an integer";
    if (!node->IsScalar() || !ParseUnsigned(text, &parsed, &why)) {
      if (why.starts_with("Violated constraint: 0 <= value")) {
        why = "Violated constraint: " + key + (text.starts_with('-') ? " >= 0" : " <= 2^64 - 1");
      }
      Fail(key, KeyPath(key) + " = " + text + ". " + why);
    }
    *value = parsed;
  }
  yaml_->resolved[key] = *value;
}

void ConfigMap::Read(const std::string& key, int* value) {
  std::int64_t wide = *value;
  Read(key, &wide);
  if (wide < -2147483647 || wide > 2147483647) {
    Fail(key, KeyPath(key) + " = " + std::to_string(wide) + ". Violated constraint: fits in 32 bits");
  }
  *value = static_cast<int>(wide);
}

void ConfigMap::Read(const std::string& key, std::string* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    if (!node->IsScalar()) Fail(key, KeyPath(key) + " is " + Describe(*node) + ". Expected a text value");
    *value = node->Scalar();
  }
  yaml_->resolved[key] = *value;
}

ConfigMap ConfigMap::Child(const std::string& key) {
  MarkUsed(key);
  const YAML::Node* node = Find(key);
  YAML::Node child_resolved = yaml_->resolved[key];
  child_resolved = YAML::Node(YAML::NodeType::Map);
  yaml_->resolved[key] = child_resolved;
  if (node != nullptr && !node->IsNull() && !node->IsMap()) {
    Fail(key, KeyPath(key) + " is " + Describe(*node) + ". Expected a map of keys to values");
  }
  return ConfigMap(node != nullptr ? *node : YAML::Node(), KeyPath(key), file_, yaml_->resolved[key]);
}

std::vector<ConfigMap> ConfigMap::ChildList(const std::string& key) {
  MarkUsed(key);
  std::vector<ConfigMap> children;
  const YAML::Node* node = Find(key);
  YAML::Node list(YAML::NodeType::Sequence);
  yaml_->resolved[key] = list;
  if (node == nullptr || node->IsNull()) return children;
  if (!node->IsSequence()) Fail(key, KeyPath(key) + " is " + Describe(*node) + ". Expected a list");
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    YAML::Node item_resolved(YAML::NodeType::Map);
    list.push_back(item_resolved);
    if (!item.IsMap()) {
      throw ConfigError(*file_ + ":" + LineOf(item.Mark()) + ": " + KeyPath(key) + "[" + std::to_string(i) +
                        "] is " + Describe(item) + ". Expected a map of keys to values");
    }
    children.emplace_back(item, KeyPath(key) + "[" + std::to_string(i) + "]", file_, list[i]);
  }
  return children;
}

YAML::Node ConfigMap::Raw(const std::string& key) {
  MarkUsed(key);
  const YAML::Node* node = Find(key);
  return node != nullptr ? *node : YAML::Node();
}

void ConfigMap::RecordResolved(const std::string& key, const YAML::Node& value) { yaml_->resolved[key] = value; }

void ConfigMap::RejectUnknownKeys() const {
  for (const Yaml::Entry& entry : yaml_->entries) {
    if (std::find(used_.begin(), used_.end(), entry.key) == used_.end()) {
      std::string known;
      for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(*file_ + ":" + LineOf(entry.key_mark) + ": unknown key " + KeyPath(entry.key) +
                        " (known keys here: " + known + ")");
    }
  }
}

namespace {

std::string ShowNode(const YAML::Node& node) {
  if (!node || node.IsNull()) return "(absent)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string FirstDifference(const YAML::Node& a, const YAML::Node& b, const std::string& path) {
  const std::string here = path.empty() ? "(the document)" : path;
  if (a.Type() != b.Type()) return here + ": " + ShowNode(a) + " (before) vs " + ShowNode(b) + " (now)";
  if (a.IsMap()) {
    for (const auto& entry : a) {
      const std::string key = entry.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b[key]) return sub + ": " + ShowNode(entry.second) + " (before) vs (absent) (now)";
      const std::string d = FirstDifference(entry.second, b[key], sub);
      if (!d.empty()) return d;
    }
    for (const auto& entry : b) {
      const std::string key = entry.first.Scalar();
      if (!a[key]) return (path.empty() ? key : path + "." + key) + ": (absent) (before) vs " + ShowNode(entry.second) + " (now)";
    }
    return "";
  }
  if (a.IsSequence()) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      const std::string d = FirstDifference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    if (a.size() != b.size()) {
      return here + ": " + std::to_string(a.size()) + " entries (before) vs " + std::to_string(b.size()) + " (now)";
    }
    return "";
  }
  if (a.IsScalar() && a.Scalar() != b.Scalar()) return here + ": " + a.Scalar() + " (before) vs " + b.Scalar() + " (now)";
  return "";
}

}  // namespace

std::string DescribeYamlDifference(const std::string& before_yaml, const std::string& now_yaml) {
  try {
    return FirstDifference(YAML::Load(before_yaml), YAML::Load(now_yaml), "");
  } catch (const YAML::Exception&) {
    return "the folder's study.resolved.yaml is not readable YAML";
  }
}

namespace {

std::string Emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

}  // namespace

std::vector<YamlSection> EmitTopLevelSections(const std::string& yaml_text) {
  std::vector<YamlSection> sections;
  for (const auto& entry : YAML::Load(yaml_text)) sections.push_back({entry.first.Scalar(), Emit(entry.second)});
  return sections;
}

std::string EmitWithoutKeys(const std::string& yaml_text, const std::vector<std::string>& excluded) {
  YAML::Node kept(YAML::NodeType::Map);
  for (const auto& entry : YAML::Load(yaml_text)) {
    const std::string key = entry.first.Scalar();
    if (std::find(excluded.begin(), excluded.end(), key) == excluded.end()) kept[key] = entry.second;
  }
  return Emit(kept);
}

std::string EmitSequenceEntry(const std::string& yaml_text, const std::string& key, std::size_t index) {
  const YAML::Node document = YAML::Load(yaml_text);
  return Emit(document[key][index]);
}

}  // namespace perch
