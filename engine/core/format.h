// Number formatting shared by error messages, writers and reports: shortest round-trip decimal.
#pragma once

#include <string>

namespace perch {

// Shortest decimal text that parses back to exactly `value` ("0.1", "1e-08", "nan", "inf").
std::string FormatDouble(double value);

// "NAME = VALUE. Violated constraint: CONSTRAINT" (the Ceres wording).
std::string ViolatedConstraint(const std::string& name, double value, const std::string& constraint);

}  // namespace perch
