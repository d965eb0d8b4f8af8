#include "engine/core/format.h"

#include <charconv>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace perch {

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";  // -0 too: one echo of zero (ParseNumber reads -0 as 0)
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

namespace {

// nan, inf, infinity and YAML 1.2's .nan, .inf, in any case, with or without a sign.
bool IsNonFiniteSpelling(std::string_view text) {
  if (text.starts_with('+') || text.starts_with('-')) text.remove_prefix(1);
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == ".nan" || lower == ".inf" || lower == "nan" || lower == "inf" || lower == "infinity";
}

// Decimal digits only after an optional sign (from_chars would take what follows "0x" as hex nowhere,
// but be explicit: an integer here is what a person writes in base ten).
bool IsDecimalInteger(std::string_view text) {
  if (text.starts_with('+') || text.starts_with('-')) text.remove_prefix(1);
  return !text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos;
}

}  // namespace

bool ParseNumber(std::string_view text, double* value, std::string* why) {
  if (IsNonFiniteSpelling(text)) {
    *why = "Violated constraint: a finite number";
    return false;
  }
  const std::string_view digits = text.starts_with('+') ? text.substr(1) : text;
  double parsed = 0.0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), parsed);
  if (digits.empty() || digits.starts_with('+') || result.ptr != digits.data() + digits.size() ||
      (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
    *why = "Expected a number";
    return false;
  }
  if (result.ec == std::errc::result_out_of_range) {
    // from_chars leaves the value alone here: strtod tells an overflow (huge) from an underflow (0).
    const double rounded = std::strtod(std::string(digits).c_str(), nullptr);
    *why = std::isinf(rounded) || std::fabs(rounded) > 1.0
               ? "The number overflows: its magnitude is above the largest double, about 1.8e308"
               : "The number underflows: its magnitude is below the smallest double, about 4.9e-324 (write 0 "
                 "if zero is meant)";
    return false;
  }
  if (!std::isfinite(parsed)) {
    *why = "Violated constraint: a finite number";
    return false;
  }
  // -0 (-0.0, -0e5) is zero: read as +0, so that every echo of it (validate, the resolved study, a
  // message, a report) prints 0 by the one rule of FormatDouble, never -0 for one and 0 for another.
  *value = parsed == 0.0 ? 0.0 : parsed;
  return true;
}

namespace {

// The decimal digits of `text` (an optional sign already checked by IsDecimalInteger) into *value;
// `out_of_range` is the message when they do not fit Int.
template <typename Int>
bool ParseDecimal(std::string_view text, Int* value, const char* out_of_range, std::string* why) {
  const std::string_view digits = text.starts_with('+') ? text.substr(1) : text;
  Int parsed = 0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), parsed);
  if (result.ec == std::errc::result_out_of_range) {
    *why = out_of_range;
    return false;
  }
  if (result.ec != std::errc() || result.ptr != digits.data() + digits.size()) {
    *why = "Expected an integer";
    return false;
  }
  *value = parsed;
  return true;
}

}  // namespace

bool ParseInteger(std::string_view text, std::int64_t* value, std::string* why) {
  if (!IsDecimalInteger(text)) {
    *why = "Expected an integer";
    return false;
  }
  return ParseDecimal(text, value, "The integer is outside the 64-bit range -9223372036854775808 ... 9223372036854775807",
                      why);
}

bool ParseUnsigned(std::string_view text, std::uint64_t* value, std::string* why) {
  if (!IsDecimalInteger(text)) {
    *why = "Expected an integer";
    return false;
  }
  if (text.starts_with('-')) {
    std::int64_t negative = 0;
    *why = ParseInteger(text, &negative, why) && negative == 0 ? "" : "Violated constraint: 0 <= value <= 2^64 - 1";
    if (why->empty()) *value = 0;
    return why->empty();
  }
  return ParseDecimal(text, value, "Violated constraint: 0 <= value <= 2^64 - 1 (18446744073709551615)", why);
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
