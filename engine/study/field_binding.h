// How a section table binds its keys to a section struct's members: the FieldSpec builder (Spec),
// one Field per key (its spec and how to read it), and ReadFields, which reads a section in table
// order. Internal to the study reader (engine/study/); the tables are engine/study/section_tables.h.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/core/config_reader.h"
#include "engine/core/format.h"
#include "engine/study/study_format.h"

namespace perch {

// Builds a FieldSpec: Spec("mass_kg").Unit("kg").About("total mass").Above(0).
class Spec {
 public:
  explicit Spec(std::string key) { spec_.key = std::move(key); }
  Spec& Unit(std::string unit) {
    spec_.unit = std::move(unit);
    return *this;
  }
  Spec& About(std::string description) {
    spec_.description = std::move(description);
    return *this;
  }
  Spec& Above(double value, std::string text = "") {
    spec_.lower = {true, value, false, std::move(text)};
    return *this;
  }
  Spec& AtLeast(double value, std::string text = "") {
    spec_.lower = {true, value, true, std::move(text)};
    return *this;
  }
  Spec& Below(double value, std::string text = "") {
    spec_.upper = {true, value, false, std::move(text)};
    return *this;
  }
  Spec& AtMost(double value, std::string text = "") {
    spec_.upper = {true, value, true, std::move(text)};
    return *this;
  }
  Spec& Note(std::string note) {
    spec_.note = std::move(note);
    return *this;
  }
  Spec& Words(std::string words) {
    spec_.constraint_words = std::move(words);
    return *this;
  }
  // The names a text key read in code accepts (a Bind'ed enum gets its table's names by itself).
  Spec& OneOf(std::vector<std::string> names) {
    spec_.allowed = std::move(names);
    return *this;
  }
  operator FieldSpec() const { return spec_; }

 private:
  FieldSpec spec_;
};

// A field of section struct S: its spec and how to reach its member.
template <typename S>
struct Field {
  FieldSpec spec;
  std::function<void(ConfigMap&, S*)> read;  // empty for kSection: the caller reads it
};

template <typename T>
constexpr FieldType TypeOf() {
  if constexpr (std::is_same_v<T, double>)
    return FieldType::kNumber;
  else if constexpr (std::is_same_v<T, bool>)
    return FieldType::kBoolean;
  else if constexpr (std::is_integral_v<T>)
    return FieldType::kInteger;
  else if constexpr (std::is_same_v<T, std::string>)
    return FieldType::kText;
  else
    return FieldType::kEnum;
}

template <typename T>
std::string DefaultText(const T& value) {
  if constexpr (std::is_same_v<T, double>)
    return FormatDouble(value);
  else if constexpr (std::is_same_v<T, bool>)
    return value ? "true" : "false";
  else if constexpr (std::is_integral_v<T>)
    return std::to_string(value);
  else if constexpr (std::is_same_v<T, std::string>)
    return value;
  else
    return ToString(value);
}

// Whether `value` lies within the spec's bounds (either absent: unbounded on that side).
bool InRange(const FieldSpec& spec, double value);

// An integer is echoed as written (9223372036854775807, not its nearest double).
template <typename T>
void CheckRange(const ConfigMap& map, const FieldSpec& spec, T value) {
  if (!spec.has_range()) return;
  const std::string text = std::is_integral_v<T> ? std::to_string(value) : FormatDouble(static_cast<double>(value));
  map.Require(spec.key, InRange(spec, static_cast<double>(value)), text, spec.Constraint());
}

// Reads the member behind `access` (a member pointer or a function returning a reference); with
// `checked_on_read`, checks the table's range right away (else the struct's IsValid() does, after
// the section's unknown keys, in its own order).
template <typename S, typename Access>
Field<S> Bind(Access access, FieldSpec spec, bool checked_on_read = false) {
  using T = std::remove_cvref_t<std::invoke_result_t<Access, S&>>;
  spec.type = TypeOf<T>();
  S defaults{};
  spec.default_value = DefaultText(std::invoke(access, defaults));
  if constexpr (NamedEnum<T>) spec.allowed = EnumNames<T>();
  Field<S> field{spec, nullptr};
  field.read = [access, spec, checked_on_read](ConfigMap& map, S* s) {
    T& member = std::invoke(access, *s);
    if constexpr (NamedEnum<T>) {
      map.ReadEnum(spec.key, &member);
    } else {
      map.Read(spec.key, &member);  // a std::uint64_t (a seed) takes 0 ... 2^64 - 1, a negative value refused
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        if (checked_on_read) CheckRange(map, spec, member);
      }
    }
  };
  return field;
}

// A nested map or list that the section's reader handles in code.
template <typename S>
Field<S> Nested(FieldSpec spec) {
  spec.type = FieldType::kSection;
  return Field<S>{spec, nullptr};
}

// Code that runs right after one key is read: nested sections and constraints between fields.
using AfterKey = std::vector<std::pair<std::string, std::function<void()>>>;

template <typename S>
const FieldSpec& SpecOf(const std::vector<Field<S>>& fields, const std::string& key) {
  for (const Field<S>& field : fields) {
    if (field.spec.key == key) return field.spec;
  }
  throw std::logic_error("no field " + key + " in the table");
}

// The map may then read only the table's keys (ConfigMap::LimitKeysTo): a key read in code beside
// the table would be one the schema, made from the table, refuses.
template <typename S>
void ReadFields(ConfigMap& map, const std::vector<Field<S>>& fields, S* s, const AfterKey& after = {}) {
  std::vector<std::string> keys;
  for (const Field<S>& field : fields) keys.push_back(field.spec.key);
  map.LimitKeysTo(std::move(keys));
  for (const Field<S>& field : fields) {
    if (field.read) field.read(map, s);
    bool handled = static_cast<bool>(field.read);
    for (const auto& [key, code] : after) {
      if (key != field.spec.key) continue;
      code();
      handled = true;
    }
    if (!handled) throw std::logic_error("the reader of " + map.path() + " does not read " + field.spec.key);
  }
}

template <typename S>
SectionSpec Describe(std::string path, std::string description, const std::vector<Field<S>>& fields) {
  SectionSpec section{std::move(path), std::move(description), {}};
  for (const Field<S>& field : fields) section.fields.push_back(field.spec);
  return section;
}

}  // namespace perch
