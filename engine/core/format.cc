#include "engine/core/format.h"

#include <charconv>
#include <cmath>

namespace perch {

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string ViolatedConstraint(const std::string& name, double value, const std::string& constraint) {
  return name + " = " + FormatDouble(value) + ". Violated constraint: " + constraint;
}

}  // namespace perch
