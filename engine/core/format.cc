#include "engine/core/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace perch {

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string PValueText(double p, double log10_p, const char* format) {
  char buffer[96];
  if (p < 1e-300) {
    std::snprintf(buffer, sizeof(buffer), "p < 1e-300 (log10 p = %.1f)", log10_p);
  } else {
    char value[64];
    std::snprintf(value, sizeof(value), format, p);
    std::snprintf(buffer, sizeof(buffer), "p = %s", value);
  }
  return buffer;
}

std::string ViolatedConstraint(const std::string& name, double value, const std::string& constraint) {
  return name + " = " + FormatDouble(value) + ". Violated constraint: " + constraint;
}

}  // namespace perch
