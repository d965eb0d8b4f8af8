// Number formatting shared by error messages, writers and reports (shortest round-trip decimal),
// and its inverse for numbers a user wrote (YAML values, cases-file cells, command-line options):
// one parser, so that `010`, `1e4`, `1e-400` or `nan` mean the same, or are refused the same way,
// wherever they are written.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace perch {

// Shortest decimal text that parses back to exactly `value` ("0.1", "1e-08", "nan", "inf"); zero of
// either sign is "0" (the sign of a zero is no information a study, a message or a report carries).
std::string FormatDouble(double value);

// A p-value as "p = 0.0123" (printf `format`, e.g. "%.4g"), or, when it is below 1e-300 (where a
// double has lost its digits or underflowed to 0), as "p < 1e-300 (log10 p = -412.3)" from its
// log10 (engine/core/statistics.h computes both).
std::string PValueText(double p, double log10_p, const char* format = "%.4g");

// A finite decimal number, the whole of `text` (an optional sign, digits, point, exponent). False with
// *why saying what is wrong, as a sentence to follow "KEY = TEXT. ": "Expected a number", "Violated
// constraint: a finite number" (nan, inf and YAML's .nan, .inf), "... underflows ...", "... overflows ...".
// A negative zero (-0, -0.0) is read as 0: a number a user writes is echoed as FormatDouble of
// what perch uses, and that is 0.
bool ParseNumber(std::string_view text, double* value, std::string* why);

// A decimal integer, the whole of `text`: `010` is ten (as in YAML 1.2), `0x10`, `1e4` and `1.0`
// are not integers. False with *why ("Expected an integer", "... outside the 64-bit range ...").
bool ParseInteger(std::string_view text, std::int64_t* value, std::string* why);
// The same for 0 <= value <= 2^64 - 1 (a seed); a negative value is out of range.
bool ParseUnsigned(std::string_view text, std::uint64_t* value, std::string* why);

// "NAME = VALUE. Violated constraint: CONSTRAINT" (the Ceres wording).
std::string ViolatedConstraint(const std::string& name, double value, const std::string& constraint);

}  // namespace perch
