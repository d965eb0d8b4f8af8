#include "engine/core/config_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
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

// yaml-cpp's tag of an untagged node: "?" (plain), "!" (quoted), "" (built in code).
bool Untagged(const YAML::Node& node) { return node.Tag().empty() || node.Tag() == "?" || node.Tag() == "!"; }

// A quoted scalar ('0.235', "true") is text in YAML, as the schema (docs/study.schema.json, type
// number, integer or boolean) says: where one of those is expected and the text would be one
// unquoted, it is refused naming the key and the value, rather than read as one (one rule for the
// loader and the schema). Quoted text that is no number either gets the usual "Expected ...".
// `kind` is "a number", "an integer" or "true or false".
void RejectQuoted(const ConfigMap& map, const std::string& key, const YAML::Node& node, const char* kind) {
  if (!node.IsScalar() || node.Tag() != "!") return;
  map.Fail(key, map.KeyPath(key) + " = \"" + node.Scalar() + "\" (quoted, so text). Expected " + kind +
                    ": write it unquoted (" + key + ": " + node.Scalar() + ")");
}

// "!!str" for the YAML core schema's tags, the local tag as written otherwise.
std::string ShownTag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.starts_with(core) ? "!!" + tag.substr(core.size()) : tag;
}

// YAML allows tab, line feed and carriage return among the C0 control characters, nothing else
// (YAML 1.2 section 5.1). yaml-cpp words a NUL as "unknown escape character": name the byte instead.
void RejectControlCharacters(const std::string& text, const std::string& file) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      continue;
    }
    if ((c >= 0x20 && c != 0x7f) || c == '\t' || c == '\r') continue;
    char byte[8];
    std::snprintf(byte, sizeof(byte), "0x%02x", c);
    const std::string what = c == 0 ? "a NUL character (byte 0)" : std::string("a control character (byte ") + byte + ")";
    throw ConfigError(file + ":" + std::to_string(line) + ": YAML syntax error: " + what + " at line " +
                      std::to_string(line) + ", column " + std::to_string(i - line_start + 1) +
                      ". Expected text (YAML allows tab, line feed and carriage return only)");
  }
}

// The line of the `---` that starts the second document: the first after the first document's
// own start (yaml-cpp marks a document at its first content, or at the end for a null one).
std::string SecondDocumentLine(const std::string& text, const YAML::Node& first) {
  const int first_line = first.Mark().line >= 0 ? first.Mark().line + 1 : 0;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((i == 0 || text[i - 1] == '\n') && line > first_line && text.compare(i, 3, "---") == 0) {
      return std::to_string(line);
    }
    if (text[i] == '\n') ++line;
  }
  return "?";
}

// Builds nothing: it only notes where each document starts.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Whether the text holds a second document, and where it starts. Never YAML::LoadAll: yaml-cpp
// 0.7 cannot consume a ',' where a document's root should be (",", "- a\n,"), so LoadAll yields
// the same null document forever while its memory grows; asking for two documents is bounded.
std::optional<YAML::Mark> SecondDocument(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  if (parser.HandleNextDocument(starts) && parser.HandleNextDocument(starts)) return starts.marks.back();
  return std::nullopt;
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  RejectControlCharacters(text, file);
  YAML::Node document;
  std::optional<YAML::Mark> second;
  try {
    document = YAML::Load(text);
    second = SecondDocument(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ":" + LineOf(e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (second) {
    const std::string marker_line = SecondDocumentLine(text, document);
    if (marker_line != "?") {
      throw ConfigError(file + ":" + marker_line + ": a second YAML document (after ---). Expected one study per file");
    }
    throw ConfigError(file + ":" + LineOf(*second) + ": YAML syntax error: text after the end of the document (" +
                      "a ',' where a value or a key should start?). Expected one study per file");
  }
  if (!Untagged(document)) {
    throw ConfigError(file + ":" + LineOf(document.Mark()) + ": the document has the YAML tag " +
                      ShownTag(document.Tag()) + ". Expected an untagged map");
  }
  return document;
}

// Only a distribution's position takes a tag (the study reader reads those from Raw nodes);
// anywhere else a tag would be silently dropped.
void RequireUntagged(const ConfigMap& map, const std::string& key, const YAML::Node& node) {
  if (Untagged(node)) return;
  map.Fail(key, map.KeyPath(key) + " = " + ShownTag(node.Tag()) + " " + Describe(node) +
                    ": a YAML tag where none is allowed. Expected an untagged value (tags such as !Uniform "
                    "are for distributions under monte_carlo.perturbations)");
}

struct ConfigMap::Yaml {
  YAML::Node node;
  YAML::Node resolved;
  struct Entry {
    std::string key;
    YAML::Node key_node;  // for its line (Mark), or, built in code, its --set origin
    YAML::Node value;
  };
  std::vector<Entry> entries;  // in file order
  std::vector<ReadRecord>* log = nullptr;  // LogReadsTo
};

ConfigMap::~ConfigMap() = default;
const YAML::Node& ConfigMap::resolved() const { return yaml_->resolved; }
ConfigMap::ConfigMap(const ConfigMap& other)
    : yaml_(std::make_unique<Yaml>(*other.yaml_)),
      path_(other.path_),
      file_(other.file_),
      origins_(other.origins_),
      used_(other.used_),
      limited_(other.limited_),
      limit_(other.limit_) {}
ConfigMap::ConfigMap(ConfigMap&& other) noexcept = default;

ConfigMap::ConfigMap(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
                     YAML::Node resolved, std::shared_ptr<const ValueOrigins> origins)
    : yaml_(std::make_unique<Yaml>(Yaml{node, resolved, {}})),
      path_(std::move(path)),
      file_(std::move(file)),
      origins_(std::move(origins)) {
  if (!yaml_->node || yaml_->node.IsNull()) return;
  if (!yaml_->node.IsMap()) {
    throw ConfigError(LocationOf(yaml_->node, path_) + ": " + (path_.empty() ? "the document" : path_) + " is " +
                      Describe(yaml_->node) + ". Expected a map of keys to values");
  }
  // yaml-cpp keeps repeated keys as separate entries and returns the first on lookup: catch them.
  for (const auto& entry : yaml_->node) {
    if (!entry.first.IsScalar()) {
      throw ConfigError(LocationOf(entry.first, path_) + ": a key in " +
                        (path_.empty() ? "the document" : path_) + " is not a plain name");
    }
    const std::string key = entry.first.Scalar();
    if (!Untagged(entry.first)) {
      throw ConfigError(LocationOf(entry.first, KeyPath(key)) + ": the key " + KeyPath(key) + " has the YAML tag " +
                        ShownTag(entry.first.Tag()) + ". Expected a plain name");
    }
    for (const Yaml::Entry& seen : yaml_->entries) {
      if (seen.key == key) {
        throw ConfigError(LocationOf(entry.first, KeyPath(key)) + ": duplicate key " + KeyPath(key) +
                          " (first given at line " + LineOf(seen.key_node.Mark()) + ")");
      }
    }
    yaml_->entries.push_back({key, entry.first, entry.second});
  }
}

void ConfigMap::LimitKeysTo(std::vector<std::string> keys) {
  limited_ = true;
  limit_ = std::move(keys);
}

void ConfigMap::LiftKeyLimit() {
  limited_ = false;
  limit_.clear();
}

const YAML::Node* ConfigMap::Find(const std::string& key) const {
  if (limited_ && std::find(limit_.begin(), limit_.end(), key) == limit_.end()) {
    throw std::logic_error("the reader of " + (path_.empty() ? std::string("the document") : path_) + " reads " + key +
                           ", which its table does not list: add it to the table (the schema is made from it)");
  }
  for (const Yaml::Entry& entry : yaml_->entries) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

bool ConfigMap::Has(const std::string& key) const {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.push_back(key);
  return Find(key) != nullptr;
}

void ConfigMap::MarkUsed(const std::string& key) {
  if (std::find(used_.begin(), used_.end(), key) == used_.end()) used_.push_back(key);
}

std::string ConfigMap::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string ConfigMap::Location(const std::string& key) const {
  for (const Yaml::Entry& entry : yaml_->entries) {
    if (entry.key == key) return LocationOf(entry.key_node, KeyPath(key));
  }
  if (yaml_->node && yaml_->node.IsMap()) return LocationOf(yaml_->node, path_);
  return *file_;
}

std::string ConfigMap::LocationOf(const YAML::Node& node, const std::string& key_path) const {
  if (node.Mark().line < 0 && origins_ != nullptr) {
    // The argument that gave this path or one above it; the latest of several wins, as it applied last.
    for (auto it = origins_->rbegin(); it != origins_->rend(); ++it) {
      const std::string& set = it->key_path;
      if (key_path.compare(0, set.size(), set) == 0 &&
          (key_path.size() == set.size() || key_path[set.size()] == '.' || key_path[set.size()] == '[')) {
        return it->argument;
      }
    }
  }
  return *file_ + ":" + LineOf(node.Mark());
}

void ConfigMap::Fail(const std::string& key, const std::string& message) const {
  throw ConfigError(Location(key) + ": " + message);
}

void ConfigMap::LogReadsTo(std::vector<ReadRecord>* log) { yaml_->log = log; }

void ConfigMap::Log(const std::string& key, const char* type, const std::string& default_text) const {
  if (yaml_->log != nullptr) yaml_->log->push_back({key, type, default_text, {}, {}, {}, {}});
}

void ConfigMap::DescribeKey(const std::string& key, const std::string& unit, const std::string& description) const {
  if (yaml_->log == nullptr) return;
  for (ReadRecord& record : *yaml_->log) {
    if (record.key != key) continue;
    record.unit = unit;
    record.description = description;
  }
}

void ConfigMap::LogEnum(const std::string& key, std::vector<std::string> allowed) const {
  if (yaml_->log == nullptr || yaml_->log->empty() || yaml_->log->back().key != key) return;
  yaml_->log->back().type = "enum";
  yaml_->log->back().allowed = std::move(allowed);
}

void ConfigMap::LogConstraint(const std::string& key, const std::string& constraint) const {
  if (yaml_->log == nullptr) return;
  for (ReadRecord& record : *yaml_->log) {
    if (record.key == key) record.constraints.push_back(constraint);
  }
}

void ConfigMap::Require(const std::string& key, bool ok, double value, const std::string& constraint) const {
  LogConstraint(key, constraint);
  if (!ok) Fail(key, ViolatedConstraint(KeyPath(key), value, constraint));
}

void ConfigMap::Require(const std::string& key, bool ok, const std::string& value_text,
                        const std::string& constraint) const {
  LogConstraint(key, constraint);
  if (!ok) Fail(key, KeyPath(key) + " = " + value_text + ". Violated constraint: " + constraint);
}

void ConfigMap::ForgetResolved(const std::string& key) { yaml_->resolved.remove(key); }

void ConfigMap::Read(const std::string& key, double* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    RequireUntagged(*this, key, *node);
    // engine/core/format.h parses every number a user writes: YAML 1.2's .nan and .inf are refused
    // as non-finite, 1e-400 as an underflow.
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    double parsed = 0.0;
    std::string why = "Expected a number";
    const bool parses = node->IsScalar() && ParseNumber(text, &parsed, &why);
    if (parses) RejectQuoted(*this, key, *node, "a number");
    if (!parses) Fail(key, KeyPath(key) + " = " + text + ". " + why);
    *value = parsed;
  }
  yaml_->resolved[key] = FormatDouble(*value);
  Log(key, "number", FormatDouble(*value));
}

void ConfigMap::Read(const std::string& key, bool* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    RequireUntagged(*this, key, *node);
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    if (text == "true" || text == "True" || text == "false" || text == "False") {
      RejectQuoted(*this, key, *node, "true or false");
    }
    if (text == "true" || text == "True") {
      *value = true;
    } else if (text == "false" || text == "False") {
      *value = false;
    } else {
      Fail(key, KeyPath(key) + " = " + text + ". Expected true or false");
    }
  }
  yaml_->resolved[key] = *value;
  Log(key, "boolean", *value ? "true" : "false");
}

void ConfigMap::Read(const std::string& key, std::int64_t* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    RequireUntagged(*this, key, *node);
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    std::int64_t parsed = 0;
    std::string why = "Expected an integer";
    const bool parses = node->IsScalar() && ParseInteger(text, &parsed, &why);
    if (parses) RejectQuoted(*this, key, *node, "an integer");
    if (!parses) Fail(key, KeyPath(key) + " = " + text + ". " + why);
    *value = parsed;
  }
  yaml_->resolved[key] = *value;
  Log(key, "integer", std::to_string(*value));
}

void ConfigMap::Read(const std::string& key, std::uint64_t* value) {
  MarkUsed(key);
  if (const YAML::Node* node = Find(key)) {
    RequireUntagged(*this, key, *node);
    const std::string text = node->IsScalar() ? node->Scalar() : Describe(*node);
    std::uint64_t parsed = 0;
    std::string why = "Expected an integer";
    const bool parses = node->IsScalar() && ParseUnsigned(text, &parsed, &why);
    if (parses) RejectQuoted(*this, key, *node, "an integer");
    if (!parses) {
      if (why.starts_with("Violated constraint: 0 <= value")) {
        why = "Violated constraint: " + key + (text.starts_with('-') ? " >= 0" : " <= 2^64 - 1");
      }
      Fail(key, KeyPath(key) + " = " + text + ". " + why);
    }
    *value = parsed;
  }
  yaml_->resolved[key] = *value;
  Log(key, "integer", std::to_string(*value));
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
    RequireUntagged(*this, key, *node);
    if (!node->IsScalar()) Fail(key, KeyPath(key) + " is " + Describe(*node) + ". Expected a text value");
    *value = node->Scalar();
  }
  yaml_->resolved[key] = *value;
  Log(key, "text", *value);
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
  if (node != nullptr) RequireUntagged(*this, key, *node);
  return ConfigMap(node != nullptr ? *node : YAML::Node(), KeyPath(key), file_, yaml_->resolved[key], origins_);
}

std::vector<ConfigMap> ConfigMap::ChildList(const std::string& key) {
  MarkUsed(key);
  std::vector<ConfigMap> children;
  const YAML::Node* node = Find(key);
  YAML::Node list(YAML::NodeType::Sequence);
  yaml_->resolved[key] = list;
  if (node == nullptr || node->IsNull()) return children;
  if (!node->IsSequence()) Fail(key, KeyPath(key) + " is " + Describe(*node) + ". Expected a list");
  RequireUntagged(*this, key, *node);
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    YAML::Node item_resolved(YAML::NodeType::Map);
    list.push_back(item_resolved);
    if (!item.IsMap()) {
      throw ConfigError(LocationOf(item, KeyPath(key) + "[" + std::to_string(i) + "]") + ": " + KeyPath(key) + "[" +
                        std::to_string(i) + "] is " + Describe(item) + ". Expected a map of keys to values");
    }
    if (!Untagged(item)) {
      throw ConfigError(LocationOf(item, KeyPath(key) + "[" + std::to_string(i) + "]") + ": " + KeyPath(key) + "[" +
                        std::to_string(i) + "] has the YAML tag " + ShownTag(item.Tag()) + ". Expected an untagged map");
    }
    children.emplace_back(item, KeyPath(key) + "[" + std::to_string(i) + "]", file_, list[i], origins_);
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
      for (const std::string& k : asked_) {
        if (std::find(used_.begin(), used_.end(), k) == used_.end()) known += (known.empty() ? "" : ", ") + k;
      }
      throw ConfigError(LocationOf(entry.key_node, KeyPath(entry.key)) + ": unknown key " + KeyPath(entry.key) +
                        (known.empty() ? " (no key is known here)" : " (known keys here: " + known + ")"));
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

// Which side is which in a difference: "(before)" and "(now)" for a resume, folder names for a merge.
struct Sides {
  std::string a;
  std::string b;
};

std::string FirstDifference(const YAML::Node& a, const YAML::Node& b, const std::string& path, const Sides& sides) {
  const std::string here = path.empty() ? "(the document)" : path;
  if (a.Type() != b.Type()) {
    return here + ": " + ShowNode(a) + " (" + sides.a + ") vs " + ShowNode(b) + " (" + sides.b + ")";
  }
  if (a.IsMap()) {
    for (const auto& entry : a) {
      const std::string key = entry.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b[key]) return sub + ": " + ShowNode(entry.second) + " (" + sides.a + ") vs (absent) (" + sides.b + ")";
      const std::string d = FirstDifference(entry.second, b[key], sub, sides);
      if (!d.empty()) return d;
    }
    for (const auto& entry : b) {
      const std::string key = entry.first.Scalar();
      if (!a[key]) {
        return (path.empty() ? key : path + "." + key) + ": (absent) (" + sides.a + ") vs " +
               ShowNode(entry.second) + " (" + sides.b + ")";
      }
    }
    return "";
  }
  if (a.IsSequence()) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      const std::string d = FirstDifference(a[i], b[i], path + "[" + std::to_string(i) + "]", sides);
      if (!d.empty()) return d;
    }
    if (a.size() != b.size()) {
      return here + ": " + std::to_string(a.size()) + " entries (" + sides.a + ") vs " + std::to_string(b.size()) +
             " (" + sides.b + ")";
    }
    return "";
  }
  if (a.IsScalar() && a.Scalar() != b.Scalar()) {
    return here + ": " + a.Scalar() + " (" + sides.a + ") vs " + b.Scalar() + " (" + sides.b + ")";
  }
  return "";
}

}  // namespace

std::string DescribeYamlDifference(const std::string& before_yaml, const std::string& now_yaml,
                                   const std::string& before_name, const std::string& now_name) {
  try {
    return FirstDifference(YAML::Load(before_yaml), YAML::Load(now_yaml), "", Sides{before_name, now_name});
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

namespace {

void FlattenInto(const YAML::Node& node, const std::string& path, std::vector<YamlLeaf>* leaves) {
  if (node.IsMap() && node.size() > 0) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      FlattenInto(entry.second, path.empty() ? key : path + "." + key, leaves);
    }
  } else if (node.IsSequence() && node.size() > 0) {
    for (std::size_t i = 0; i < node.size(); ++i) FlattenInto(node[i], path + "[" + std::to_string(i) + "]", leaves);
  } else {
    leaves->push_back({path, node.IsMap() ? "{}" : node.IsSequence() ? "[]" : node.IsScalar() ? node.Scalar() : "~"});
  }
}

}  // namespace

bool FlattenYamlLeaves(const std::string& yaml_text, std::vector<YamlLeaf>* leaves) {
  leaves->clear();
  try {
    FlattenInto(YAML::Load(yaml_text), "", leaves);
    return true;
  } catch (const YAML::Exception&) {
    leaves->clear();
    return false;
  }
}

std::string EmitSequenceEntry(const std::string& yaml_text, const std::string& key, std::size_t index) {
  const YAML::Node document = YAML::Load(yaml_text);
  return Emit(document[key][index]);
}

}  // namespace perch
