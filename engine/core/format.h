// Number formatting shared by error messages, writers and reports: shortest round-trip decimal.
#pragma once

#include <string>

namespace perch {

// Shortest decimal text that parses back to exactly `value` ("0.1", "1e-08", "nan", "inf").
std::string FormatDouble(double value);

// A p-value as "p = 0.0123" (printf `format`, e.g. "%.4g"), or, when it is below 1e-300 (where a
// double has lost its digits or underflowed to 0), as "p < 1e-300 (log10 p = -412.3)" from its
// log10 (engine/core/statistics.h computes both).
std::string PValueText(double p, double log10_p, const char* format = "%.4g");

// "NAME = VALUE. Violated constraint: CONSTRAINT" (the Ceres wording).
std::string ViolatedConstraint(const std::string& name, double value, const std::string& constraint);

}  // namespace perch
