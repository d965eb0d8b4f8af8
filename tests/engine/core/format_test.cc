// Tests for engine/core/format.h: shortest round-trip decimals and the Ceres wording.
#include "engine/core/format.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace perch {
namespace {

TEST(FormatTest, ShortestDecimalThatRoundTrips) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1e-8), "1e-08");
  EXPECT_EQ(FormatDouble(-1.0), "-1");
  EXPECT_EQ(FormatDouble(3.0), "3");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double v : {1.0 / 3.0, std::nextafter(1.0, 2.0), 6.02214076e23, -4.9e-324, 0.40167829821300001}) {
    const std::string text = FormatDouble(v);
    double parsed = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), parsed);
    EXPECT_EQ(parsed, v) << text;  // bit for bit
  }
}

// A p-value that underflowed (or lost its digits) prints its log10, never "0".
TEST(FormatTest, PValueTextShowsLog10BelowTheDoubleRange) {
  EXPECT_EQ(PValueText(0.0, -412.34), "p < 1e-300 (log10 p = -412.3)");
  EXPECT_EQ(PValueText(4.9e-324, -323.3), "p < 1e-300 (log10 p = -323.3)");
  EXPECT_EQ(PValueText(0.0123456, -1.9085), "p = 0.01235");
  EXPECT_EQ(PValueText(2e-300, -299.7, "%.3g"), "p = 2e-300");
  EXPECT_EQ(PValueText(1.0, 0.0), "p = 1");
}

TEST(FormatTest, ViolatedConstraintUsesTheCeresWording) {
  EXPECT_EQ(ViolatedConstraint("vehicle.mass_kg", -1.0, "mass_kg > 0"),
            "vehicle.mass_kg = -1. Violated constraint: mass_kg > 0");
}

}  // namespace
}  // namespace perch
