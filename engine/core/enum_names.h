// One name table per enum, from which both directions, the config reader's accepted values and the
// study schema are derived. An enum opts in beside its declaration:
//   inline constexpr EnumName<PitchProfile> kPitchProfileNames[] = {{PitchProfile::kCubic, "cubic"}, ...};
//   constexpr std::span<const EnumName<PitchProfile>> NamesOf(PitchProfile) { return kPitchProfileNames; }
// and ToString, FromString and EnumNameList below then work for it (found by argument lookup).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace perch {

template <typename Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

template <typename Enum>
concept NamedEnum = requires(Enum e) {
  { NamesOf(e) } -> std::convertible_to<std::span<const EnumName<Enum>>>;
};

// The value's name; "unknown" for a value outside the table.
template <NamedEnum Enum>
std::string ToString(Enum value) {
  for (const EnumName<Enum>& entry : NamesOf(Enum{})) {
    if (entry.value == value) return std::string(entry.name);
  }
  return "unknown";
}

// Exact match of a name in the table; false (and *value untouched) otherwise.
template <NamedEnum Enum>
bool FromString(std::string_view text, Enum* value) {
  for (const EnumName<Enum>& entry : NamesOf(Enum{})) {
    if (entry.name == text) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// Every name, in table order.
template <NamedEnum Enum>
std::vector<std::string> EnumNames() {
  std::vector<std::string> names;
  for (const EnumName<Enum>& entry : NamesOf(Enum{})) names.emplace_back(entry.name);
  return names;
}

// "a, b, c": the accepted values, for messages.
template <NamedEnum Enum>
std::string EnumNameList() {
  std::string list;
  for (const std::string& name : EnumNames<Enum>()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace perch
