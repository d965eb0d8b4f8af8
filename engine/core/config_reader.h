// Strict, line-aware reading of one YAML map: every key must be known, none may repeat, each
// value is type- and range-checked, and every value used (read or defaulted) is recorded so the
// resolved configuration can be written beside the results. Used by the study loader and by
// each controller variant for its own options.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/enum_names.h"


// Declared only: yaml-cpp's headers stay in config_reader.cc and in the study reader
// (engine/study/), the files that handle YAML nodes. Everyone else reads keys through ConfigMap.
namespace YAML {
class Node;
}  // namespace YAML

namespace perch {

// Thrown by ConfigMap on bad input; the study loader turns it into an error value.
// what() reads "FILE:LINE: KEY = VALUE. Violated constraint: ..." or "FILE:LINE: unknown key ...".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Values that came from the command line (`--set KEY=VALUE`, engine/study/set_overrides.h) rather
// than from the file: the key path of each (as ConfigMap names it: controllers[1].position_gain_Npm)
// with the argument that gave it. A message about such a value, or about anything under it, names
// the argument instead of a line of the file.
struct ValueOrigin {
  std::string key_path;
  std::string argument;  // "--set controllers.Mod.position_gain_Npm=-1"
};
using ValueOrigins = std::vector<ValueOrigin>;

// One key a reader asked for, as a ConfigMap logs it (ConfigMap::LogReadsTo): how tools describe
// a format that is read in code, such as a controller type's options (from its factory itself).
struct ReadRecord {
  std::string key;
  std::string type;          // "number", "integer", "boolean", "text" or "enum"
  std::string default_text;  // the value it kept when absent, as the resolved study writes it
  std::vector<std::string> allowed;      // "enum": the accepted names
  std::vector<std::string> constraints;  // the constraints of Require on it ("gain >= 0")
  std::string unit;          // ConfigMap::DescribeKey: "N/m"; empty for a pure number, a switch or a name
  std::string description;   // ConfigMap::DescribeKey: what the key does
};

class ConfigMap {
 public:
  // `node` must be a map (or null, read as an empty map). `path` is the dotted key path of this
  // map ("" for the document root), `file` the source file name for messages. `resolved` receives
  // every value used, in reading order. `origins`: the values of the tree that came from the command
  // line (built in code, so without a line), which messages locate by their argument instead.
  ConfigMap(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file, YAML::Node resolved,
            std::shared_ptr<const ValueOrigins> origins = nullptr);
  ~ConfigMap();
  ConfigMap(const ConfigMap& other);
  ConfigMap(ConfigMap&& other) noexcept;
  ConfigMap& operator=(const ConfigMap& other) = delete;
  ConfigMap& operator=(ConfigMap&& other) = delete;

  // Each Read leaves *value untouched (the documented default) when the key is absent.
  void Read(const std::string& key, double* value);
  void Read(const std::string& key, bool* value);
  void Read(const std::string& key, std::int64_t* value);
  void Read(const std::string& key, std::uint64_t* value);  // 0 ... 2^64 - 1 (a seed)
  void Read(const std::string& key, int* value);
  void Read(const std::string& key, std::string* value);
  // Reads one of the names of the enum's table (engine/core/enum_names.h).
  template <NamedEnum Enum>
  void ReadEnum(const std::string& key, Enum* value);

  // Range checks on a value already read, with the key's location in the message.
  void Require(const std::string& key, bool ok, double value, const std::string& constraint) const;
  // The same with the value as written (an integer beyond 2^53 keeps its digits).
  void Require(const std::string& key, bool ok, const std::string& value_text, const std::string& constraint) const;

  // Whether the map gives `key`; a key asked about is one the reader knows, so an unknown key's
  // message lists it (an optional section the study leaves out included).
  bool Has(const std::string& key) const;
  // A nested map (absent: an empty one).
  ConfigMap Child(const std::string& key);
  // A nested sequence of maps (absent: empty).
  std::vector<ConfigMap> ChildList(const std::string& key);
  // A raw node, for values with their own structure (distributions); marks the key as used.
  YAML::Node Raw(const std::string& key);
  // Records a value computed by the reader of a Raw node.
  void RecordResolved(const std::string& key, const YAML::Node& value);
  // Leaves a key already read out of the resolved node: an option whose value switches a feature
  // off is then written only when on (controllers/option_table.h, OffAtZero).
  void ForgetResolved(const std::string& key);

  // From now on, append a ReadRecord to *log for each key a Read asks for (and note its Require
  // constraints): for describing options read in code. *log must outlive the map and its copies.
  void LogReadsTo(std::vector<ReadRecord>* log);
  // Notes the unit and meaning of a key already read in its ReadRecord (when logging): a format
  // read in code (a controller type's option table, controllers/option_table.h) documents itself.
  void DescribeKey(const std::string& key, const std::string& unit, const std::string& description) const;

  // From now on a Read, Has, Child, ChildList or Raw of a key outside `keys` is a programmer error
  // (std::logic_error): a section read through its table (ReadFields, engine/study/field_binding.h)
  // can read no key the table lacks, so none the schema and the reference page lack. LiftKeyLimit
  // ends it (a controller entry's factory then reads its own table, controllers/option_table.h).
  void LimitKeysTo(std::vector<std::string> keys);
  void LiftKeyLimit();

  // Throws on the first key that no Read/Child/Raw asked for.
  void RejectUnknownKeys() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string Location(const std::string& key) const;  // "FILE:LINE" of the key (or of the map)
  // "FILE:LINE" of `node` (a key or value of this map's tree at `key_path`), or the `--set`
  // argument that gave it.
  std::string LocationOf(const YAML::Node& node, const std::string& key_path) const;
  std::string KeyPath(const std::string& key) const;   // "plan.time_scale"
  const std::string& path() const { return path_; }     // "plan" ("" for the document root)
  const std::string& file() const { return *file_; }
  const YAML::Node& resolved() const;

 private:
  const YAML::Node* Find(const std::string& key) const;
  void MarkUsed(const std::string& key);
  void Log(const std::string& key, const char* type, const std::string& default_text) const;
  void LogEnum(const std::string& key, std::vector<std::string> allowed) const;
  void LogConstraint(const std::string& key, const std::string& constraint) const;

  struct Yaml;  // the map's node, its entries in file order and the resolved node (config_reader.cc)
  std::unique_ptr<Yaml> yaml_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::shared_ptr<const ValueOrigins> origins_;  // TraceOrigins; null: every value is the file's
  std::vector<std::string> used_;
  mutable std::vector<std::string> asked_;  // keys Has() was asked about: known, not read
  bool limited_ = false;                     // LimitKeysTo: only limit_ may be asked for
  std::vector<std::string> limit_;
};

template <NamedEnum Enum>
void ConfigMap::ReadEnum(const std::string& key, Enum* value) {
  std::string text = ToString(*value);
  Read(key, &text);
  LogEnum(key, EnumNames<Enum>());
  if (!FromString(text, value)) {
    Fail(key, KeyPath(key) + " = " + text + ". Violated constraint: one of " + EnumNameList<Enum>());
  }
}

// Fails at `key` of `map` when `node` (its value) carries a YAML tag (`!Uniform`, `!!str`): only
// distribution positions take one, and their reader handles it.
void RequireUntagged(const ConfigMap& map, const std::string& key, const YAML::Node& node);

// Parses YAML text (a file's contents) into a node; throws ConfigError with "FILE:LINE: ..." on a
// syntax error, a control character YAML does not allow (a NUL), or a second document after `---`.
// Empty text is a null node. Duplicate keys are caught later by ConfigMap, at every level.
YAML::Node ParseYaml(const std::string& text, const std::string& file);

// The first difference between two YAML documents, as "KEY: A (before) vs B (now)" (the words in
// parentheses are before_name and now_name: a merge names its two shard folders); empty when they
// are the same tree (they may still differ in formatting).
std::string DescribeYamlDifference(const std::string& before_yaml, const std::string& now_yaml,
                                   const std::string& before_name = "before", const std::string& now_name = "now");

// Text in, text out, for callers that hash parts of a resolved study (reports/gate/baseline.cc) without
// handling YAML nodes. Each result is yaml-cpp's emitted form of the parsed part (no final newline),
// so it is stable for a given resolved text. `yaml_text` must be a map document.
struct YamlSection {
  std::string key;
  std::string emitted;
};
// Every top-level entry, in document order.
std::vector<YamlSection> EmitTopLevelSections(const std::string& yaml_text);
// The document without the top-level keys in `excluded`.
std::string EmitWithoutKeys(const std::string& yaml_text, const std::vector<std::string>& excluded);
// Entry `index` of the top-level sequence `key` ("~" when there is none).
std::string EmitSequenceEntry(const std::string& yaml_text, const std::string& key, std::size_t index);

// Every scalar of the document with its key path ("monte_carlo.seed", "controllers[1].gains.k_x"), in
// document order; an empty map or sequence is one entry whose value is "{}" or "[]", a null "~".
// False (and no leaves) for text that does not parse.
struct YamlLeaf {
  std::string path;
  std::string value;
};
bool FlattenYamlLeaves(const std::string& yaml_text, std::vector<YamlLeaf>* leaves);

}  // namespace perch
