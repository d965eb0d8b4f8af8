#include "engine/study/set_overrides.h"

#include <yaml-cpp/yaml.h>

namespace perch {
namespace {

[[noreturn]] void Refuse(const std::string& argument, const std::string& why) {
  throw ConfigError("--set " + argument + ": " + why);
}

// A copy of `node` built in code: no node of it keeps a mark, so that ConfigMap locates whatever it
// says about the value by its argument (ValueOrigins), not by a line of the argument's own text.
YAML::Node BuiltInCode(const YAML::Node& node) {
  YAML::Node copy;
  if (node.IsScalar()) {
    copy = YAML::Node(node.Scalar());
  } else if (node.IsSequence()) {
    copy = YAML::Node(YAML::NodeType::Sequence);
    for (const YAML::Node& item : node) copy.push_back(BuiltInCode(item));
  } else if (node.IsMap()) {
    copy = YAML::Node(YAML::NodeType::Map);
    for (const auto& entry : node) copy.force_insert(BuiltInCode(entry.first), BuiltInCode(entry.second));
  } else {
    copy = YAML::Node(YAML::NodeType::Null);
  }
  copy.SetTag(node.Tag());  // "?" plain, "!" quoted (then text), or a distribution's !Uniform
  return copy;
}

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot = key.find('.'); ; dot = key.find('.', from)) {
    parts.push_back(key.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

// The entry of `list` whose name is `name`, or a refusal listing the names there are.
std::size_t EntryNamed(const YAML::Node& list, const std::string& name, const std::string& argument,
                       const std::string& shown) {
  std::string names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry_name = list[i].IsMap() ? list[i]["name"] : YAML::Node();
    if (!entry_name || !entry_name.IsScalar()) continue;
    if (entry_name.Scalar() == name) return i;
    names += (names.empty() ? "" : ", ") + entry_name.Scalar();
  }
  Refuse(argument, shown + " has no entry named " + name +
                       (names.empty() ? std::string(" (it has no named entries)") : " (its entries: " + names + ")"));
}

}  // namespace

void ApplySetArguments(const std::vector<std::string>& arguments, YAML::Node document, ValueOrigins* origins) {
  for (const std::string& argument : arguments) {
    const std::size_t equals = argument.find('=');
    if (equals == std::string::npos || equals == 0) {
      Refuse(argument, "expected KEY=VALUE, e.g. --set controllers.Mod.position_gain_Npm=9.1 (a list's entry by its name)");
    }
    const std::vector<std::string> parts = Split(argument.substr(0, equals));
    YAML::Node value;
    try {
      value = YAML::Load(argument.substr(equals + 1));
    } catch (const YAML::Exception& e) {
      Refuse(argument, "the value is not YAML: " + e.msg);
    }
    YAML::Node node = document;
    std::string shown;  // the dotted path so far, as the argument wrote it
    std::string path;   // the same as ConfigMap names it (controllers[1])
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& part = parts[i];
      if (part.empty()) Refuse(argument, "an empty key in " + argument.substr(0, equals));
      const bool last = i + 1 == parts.size();
      if (node.IsSequence()) {
        if (last) Refuse(argument, shown + " is a list: name a key of one of its entries (" + shown + "." + part + ".KEY)");
        const std::size_t index = EntryNamed(node, part, argument, shown);
        node.reset(node[index]);
        path += "[" + std::to_string(index) + "]";
      } else if (node.IsMap() || node.IsNull() || !node.IsDefined()) {
        path += (path.empty() ? "" : ".") + part;
        if (last) {
          node.remove(part);  // the key too is the argument's, so a message about it names the argument
          node[part] = BuiltInCode(value);
        } else {
          if (!node[part] || node[part].IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
          node.reset(node[part]);
        }
      } else {
        Refuse(argument, shown + " is the value " + node.Scalar() + ", which has no keys");
      }
      shown += (shown.empty() ? "" : ".") + part;
    }
    origins->push_back({path, "--set " + argument});
  }
}

}  // namespace perch
