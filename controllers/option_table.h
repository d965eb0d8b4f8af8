// A controller type's options as one table: each key with its unit, its meaning and how it is read
// (and range-checked) into the type's options struct. The factory reads through the table, so the
// options the study format lists (logged from the factory, engine/study/study_format.h) carry the
// unit and meaning written here, and docs/study-format.md shows them beside the loader's own keys.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/core/config_reader.h"
#include "engine/core/enum_names.h"

namespace perch {

template <typename O>
using OptionReader = std::function<void(ConfigMap&, const std::string& key, O*)>;

template <typename O>
struct OptionRow {
  std::string key;
  std::string unit;         // "N/m"; empty for a pure number, a switch or a name
  std::string description;  // what it does, shortly (docs/controllers.md gives the why)
  OptionReader<O> read;
};

// Reads the member as it is: a number, an integer, a switch or one of an enum's names.
template <typename O, typename T>
OptionReader<O> AsIs(T O::*member) {
  return [member](ConfigMap& map, const std::string& key, O* o) {
    if constexpr (NamedEnum<T>) {
      map.ReadEnum(key, &(o->*member));
    } else {
      map.Read(key, &(o->*member));
    }
  };
}

// A number >= 0 (a gain).
template <typename O>
OptionReader<O> AtLeastZero(double O::*member) {
  return [member](ConfigMap& map, const std::string& key, O* o) {
    map.Read(key, &(o->*member));
    map.Require(key, o->*member >= 0.0, o->*member, key + " >= 0");
  };
}

// A number >= 0 whose 0 switches a feature off (an option that adds controller state): written to
// study.resolved.yaml only when on, so a study that leaves it off keeps the resolved form, and so
// every hash and baseline identity, it had before the option existed.
template <typename O>
OptionReader<O> OffAtZero(double O::*member) {
  return [member](ConfigMap& map, const std::string& key, O* o) {
    AtLeastZero(member)(map, key, o);
    if (o->*member == 0.0) map.ForgetResolved(key);
  };
}

// A number > 0 (a tolerance or a scale).
template <typename O>
OptionReader<O> AboveZero(double O::*member) {
  return [member](ConfigMap& map, const std::string& key, O* o) {
    map.Read(key, &(o->*member));
    map.Require(key, o->*member > 0.0, o->*member, key + " > 0");
  };
}

// An integer in [low, high].
template <typename O>
OptionReader<O> Within(int O::*member, int low, int high) {
  return [member, low, high](ConfigMap& map, const std::string& key, O* o) {
    map.Read(key, &(o->*member));
    map.Require(key, o->*member >= low && o->*member <= high, o->*member,
                std::to_string(low) + " <= " + key + " <= " + std::to_string(high));
  };
}

// Reads every option in table order (the order of study.resolved.yaml) and notes its unit and
// meaning for the format description (ConfigMap::DescribeKey).
template <typename O>
void ReadOptions(ConfigMap& map, const std::vector<OptionRow<O>>& table, O* o) {
  for (const OptionRow<O>& option : table) {
    option.read(map, option.key, o);
    map.DescribeKey(option.key, option.unit, option.description);
  }
}

}  // namespace perch
